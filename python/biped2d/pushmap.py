"""Push maps from Python, on this machine or spread over a Ray cluster.

``push_map(scenario, ray=None, ...)`` gives the map ``biped2d pushmap SCENARIO --out map.json``
writes, as a dict: the largest horizontal push survived per push duration, moment in state 0
and direction. With ``ray=True`` (a local Ray, started if none is running) or ``ray="ADDRESS"``
(a cluster), the runs are Ray tasks, a chunk each; the table is the same, bit for bit, because
every run is deterministic. Workers need the biped2d package; the scenario travels as its text,
so characters and gaits it names by path are read on the workers, relative to their working
folder (built-in names need nothing).
"""

import json
import time

from . import _native
from ._spread import source, spread


def _run_chunk(shared, jobs):
    from biped2d import _native as native  # on a Ray worker

    text, options = shared
    return native.push_map_run(text, jobs, options)


def push_map(scenario, *, ray=None, durations=(0.1, 0.2, 0.4), phases=6, max_force=2000.0,
             force_step=25.0, point=(0.0, 0.0), chunks=None):
    """The push map of a scenario (a path or TOML text), as a dict; see the module's
    documentation. ``point`` is where the push acts, in the pushed link's frame (m)."""
    options = {"durations": [float(d) for d in durations], "phases": int(phases),
               "max_force": float(max_force), "force_step": float(force_step),
               "point": (float(point[0]), float(point[1]))}
    _, text, _ = source(scenario)
    jobs = _native.push_map_jobs(options)
    start = time.perf_counter()
    survived = spread(_run_chunk, (text, options), jobs, ray=ray, chunks=chunks)
    wall = time.perf_counter() - start
    return json.loads(_native.push_map_assemble(text, survived, wall, options))
