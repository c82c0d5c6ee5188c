"""Sweeps from Python, on this machine or spread over a Ray cluster.

``sweep(scenario, param, start, stop, step, ray=None)`` gives what ``biped2d sweep SCENARIO
--param KEY --from A --to B --step S --out sweep.json`` writes, as a dict: per value of the key,
whether the character fell, when, and how far and fast it went. ``ray`` is as for
``biped2d.push_map``; the points are the same, bit for bit, wherever they ran. The scenario
travels as its text with its folder, against which workers read the characters and gaits it
names by path (a cluster's workers need the same folder; built-in names need nothing).
"""

import json
import time

from . import _native
from ._spread import source, spread


def _run_chunk(shared, values):
    from biped2d import _native as native  # on a Ray worker

    name, text, base, param = shared
    return json.loads(native.sweep_run(name, text, base, param, values))


def sweep(scenario, param, start, stop, step, *, ray=None, chunks=None):
    """Runs a scenario (a path or TOML text) once per value of the dotted key ``param``
    (``terrain.angle_deg``, ``push[0].force``) from ``start`` to ``stop`` by ``step``; returns
    ``{"param", "points", "wall_time"}`` as the command line's JSON."""
    name, text, base = source(scenario)
    values = _native.sweep_values(name, param, float(start), float(stop), float(step))
    _native.sweep_check(name, text, base, param, values)  # here, before any worker starts
    began = time.perf_counter()
    points = spread(_run_chunk, (name, text, base, param), values, ray=ray, chunks=chunks)
    return {"param": param, "points": points, "wall_time": time.perf_counter() - began}
