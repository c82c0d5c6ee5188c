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
import os
import pathlib
import time

from . import _native


def _text(scenario):
    path = pathlib.Path(scenario) if not str(scenario).count("\n") else None
    if path is not None and path.is_file():
        return path.read_text()
    return str(scenario)


def _run_chunk(text, jobs, options):
    from biped2d import _native as native  # on a Ray worker

    return native.push_map_run(text, jobs, **options)


def push_map(scenario, *, ray=None, durations=(0.1, 0.2, 0.4), phases=6, max_force=2000.0,
             force_step=25.0, point=(0.0, 0.0), chunks=None):
    """The push map of a scenario (a path or TOML text), as a dict; see the module's
    documentation. ``point`` is where the push acts, in the pushed link's frame (m)."""
    options = {"durations": [float(d) for d in durations], "phases": int(phases),
               "max_force": float(max_force), "force_step": float(force_step),
               "point": (float(point[0]), float(point[1]))}
    text = _text(scenario)
    jobs = _native.push_map_jobs(**options)
    start = time.perf_counter()
    if ray is None or ray is False:
        survived = _native.push_map_run(text, jobs, **options)
    else:
        import ray as ray_lib

        if not ray_lib.is_initialized():
            ray_lib.init(address=None if ray is True else ray, include_dashboard=False,
                         log_to_driver=False)
        cpus = int(ray_lib.cluster_resources().get("CPU", os.cpu_count() or 1))
        n = max(1, min(len(jobs), chunks or 4 * cpus))
        size = -(-len(jobs) // n)
        task = ray_lib.remote(_run_chunk)
        text_ref = ray_lib.put(text)
        pending = [task.remote(text_ref, jobs[i:i + size], options)
                   for i in range(0, len(jobs), size)]
        survived = [up for chunk in ray_lib.get(pending) for up in chunk]
    wall = time.perf_counter() - start
    return json.loads(_native.push_map_assemble(text, survived, wall, **options))
