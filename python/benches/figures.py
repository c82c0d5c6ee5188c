"""Figures for the Python package, one process, medians of 3 runs:

- 64 scenarios (the shipped ones, over and over) by 64 calls of ``simulate`` in a row and by
  one ``simulate_many``, and the ratio;
- ``Simulation.step()`` calls a second for human16 at the control rate (one step a call);
- with gymnasium installed, environment steps a second of ``biped2d/Walk-v0`` and
  ``Walk7-v0`` (one step: 1/240 s simulated) and, with ``gymnasium[box2d]``, of
  ``BipedalWalker-v3`` (one step: 1/50 s).

Run: ``python python/benches/figures.py`` after ``pip install ./python``.
"""

import os
import pathlib
import statistics
import time

import biped2d

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENARIOS = sorted((ROOT / "scenarios").glob("*.toml"))


def median_time(f, repeats=3):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        f()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main():
    batch = (SCENARIOS * 5)[:64]
    one_by_one = median_time(lambda: [biped2d.simulate(s) for s in batch])
    together = median_time(lambda: biped2d.simulate_many(batch))
    print(f"{len(batch)} scenarios on {os.cpu_count()} cores: simulate in a row "
          f"{one_by_one:.2f} s, simulate_many {together:.2f} s, "
          f"{one_by_one / together:.2f} times faster")
    sim = biped2d.Simulation(ROOT / "scenarios" / "walk_human16.toml")
    n = 20000

    def steps():
        for _ in range(n):
            sim.step()

    per_call = median_time(steps) / n
    print(f"Simulation.step() for human16 at {1 / sim.time_step:.0f} Hz: "
          f"{1 / per_call:,.0f} calls a second")
    try:
        import gymnasium as gym
        import numpy as np
    except ImportError:
        return
    for env_id in ("biped2d/Walk-v0", "biped2d/Walk7-v0", "BipedalWalker-v3"):
        try:
            env = gym.make(env_id)
        except gym.error.Error:
            continue  # BipedalWalker needs gymnasium[box2d]
        env.reset(seed=0)
        zero = np.zeros(env.action_space.shape, dtype=np.float32)

        def env_steps():
            for _ in range(n):
                _, _, terminated, truncated, _ = env.step(zero)
                if terminated or truncated:
                    env.reset()

        per_step = median_time(env_steps) / n
        print(f"{env_id} (zero actions): {1 / per_step:,.0f} environment steps a second")

if __name__ == "__main__":
    main()
