"""biped2d from Python: run scenario files and step a walking character.

- ``simulate(scenario)`` runs one scenario (a path or TOML text) and returns the report
  ``biped2d simulate --json`` prints, as a dict.
- ``simulate_many(scenarios)`` runs many in parallel inside the extension (the GIL released)
  and returns the reports in order.
- ``push_map(scenario, ray=None, ...)`` measures a push map, here or as Ray tasks
  (``ray=True`` for a local Ray, ``ray="ADDRESS"`` for a cluster); see ``biped2d.pushmap``.
- ``sweep(scenario, param, start, stop, step, ray=None)`` runs one key over a range, here or as
  Ray tasks; see ``biped2d.sweeps``.
- ``Simulation(scenario)`` opens a scenario's stage to step it yourself: ``step(dt)``,
  ``observation()``, ``push(...)``, ``set_gait``, ``set_speed``, ``snapshot()``/``restore()``.

With gymnasium installed, importing biped2d registers the environments ``biped2d/Walk-v0``
(human16) and ``biped2d/Walk7-v0`` (biped7); see ``biped2d.envs``.

Units are SI (m, kg, s, N, rad). Bad input raises ``ScenarioError`` (a ``ValueError``) whose
``file``, ``key`` and ``problem`` say what was wrong, as the command line's message does.
"""

import json

from ._native import ScenarioError, Simulation, Snapshot
from ._native import simulate as _simulate
from ._native import simulate_many as _simulate_many
from .pushmap import push_map
from .sweeps import sweep

__all__ = ["ScenarioError", "Simulation", "Snapshot", "push_map", "simulate", "simulate_many",
           "sweep"]

try:
    import gymnasium as _gymnasium  # noqa: F401  (optional: pip install "./python[gym]")
except ImportError:
    pass
else:
    from .envs import register as _register

    _register()


def simulate(scenario):
    """Runs a scenario (a path or TOML text) and returns its report as a dict."""
    return json.loads(_simulate(str(scenario)))


def simulate_many(scenarios):
    """Runs scenarios (paths or TOML texts) in parallel; returns their reports, in order."""
    return [json.loads(r) for r in _simulate_many([str(s) for s in scenarios])]
