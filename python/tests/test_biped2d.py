"""The Python package against the command line: the same reports for the shipped scenarios,
bit for bit; many runs in parallel in order; a step-level simulation with snapshots; bad input
raising ScenarioError with the CLI's file, key and problem.

Run with ``python -m unittest discover -s python/tests`` after ``pip install ./python``; the
command line is ``$BIPED2D`` (default: the workspace's release or debug build).
"""

import json
import math
import os
import pathlib
import subprocess
import tempfile
import unittest

import biped2d

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENARIOS = sorted((ROOT / "scenarios").glob("*.toml"))
# Fields that vary between identical runs.
CLOCK = ("wall_time", "realtime_factor")


def cli():
    given = os.environ.get("BIPED2D")
    if given:
        return given
    for build in ("release", "debug"):
        path = ROOT / "target" / build / "biped2d"
        if path.exists():
            return str(path)
    raise unittest.SkipTest("no biped2d binary: build the workspace or set BIPED2D")


def without_clock(report):
    return {k: v for k, v in report.items() if k not in CLOCK}


class Reports(unittest.TestCase):
    def test_simulate_gives_the_command_lines_report_for_every_shipped_scenario(self):
        self.assertGreaterEqual(len(SCENARIOS), 10)
        for path in SCENARIOS:
            with self.subTest(scenario=path.name):
                out = subprocess.run(
                    [cli(), "simulate", str(path), "--json"],
                    check=True, capture_output=True, text=True,
                ).stdout
                expected = without_clock(json.loads(out))
                got = without_clock(biped2d.simulate(path))
                # json round-trips floats exactly: equal dicts are equal bits.
                self.assertEqual(got, expected)

    def test_simulate_many_gives_the_same_reports_in_order(self):
        paths = SCENARIOS[:6] + SCENARIOS[:2]
        many = biped2d.simulate_many(paths)
        self.assertEqual(len(many), len(paths))
        for path, report in zip(paths, many):
            self.assertEqual(without_clock(report), without_clock(biped2d.simulate(path)))

    def test_scenario_text_runs_like_a_file(self):
        text = 'duration = 3.0\ncharacter = "biped7"\ngait = "walk"\n'
        report = biped2d.simulate(text)
        self.assertFalse(report["fell"])
        self.assertGreater(report["distance"], 1.0)


class Errors(unittest.TestCase):
    def test_bad_input_raises_the_command_lines_file_key_and_problem(self):
        with tempfile.TemporaryDirectory() as d:
            bad = pathlib.Path(d) / "bad.toml"
            bad.write_text('duration = 5.0\ncharacter = "biped7"\ngait = "walk"\n'
                           '[terrain]\nkind = "slope"\nstart = 1.0\nangle_deg = 60.0\n')
            cli_run = subprocess.run([cli(), "simulate", str(bad)], capture_output=True,
                                     text=True)
            self.assertEqual(cli_run.returncode, 2)
            with self.assertRaises(biped2d.ScenarioError) as caught:
                biped2d.simulate(bad)
            e = caught.exception
            self.assertIsInstance(e, ValueError)
            self.assertEqual(e.file, str(bad))
            self.assertEqual(e.key, "terrain.angle_deg")
            self.assertIn("45 degrees", e.problem)
            self.assertEqual(cli_run.stderr.strip(), f"biped2d: {e}")
            # simulate_many checks every scenario first and raises the same.
            with self.assertRaises(biped2d.ScenarioError):
                biped2d.simulate_many([SCENARIOS[0], bad])

    def test_neither_a_file_nor_text_is_an_error(self):
        with self.assertRaises(biped2d.ScenarioError) as caught:
            biped2d.simulate("no/such/scenario.toml")
        self.assertIn("neither a scenario file nor scenario text", str(caught.exception))

    def test_bad_arguments_to_a_simulation_raise_value_errors(self):
        sim = biped2d.Simulation(ROOT / "scenarios" / "walk_biped7.toml")
        with self.assertRaises(ValueError):
            sim.push((math.nan, 0.0), 0.1)
        with self.assertRaises(ValueError):
            sim.push((100.0, 0.0), 0.1, link="tail")
        with self.assertRaises(ValueError):
            sim.step(-1.0)
        n = len(sim.joint_names)
        with self.assertRaises(ValueError):
            sim.act([math.nan] * n, 0.3)
        with self.assertRaises(ValueError):
            sim.set_targets([0.0] * (n - 1))
        with self.assertRaises(biped2d.ScenarioError):
            sim.set_gait("moonwalk")


class Stepping(unittest.TestCase):
    def test_a_simulation_steps_observes_pushes_and_restores_bit_for_bit(self):
        sim = biped2d.Simulation(str(ROOT / "scenarios" / "walk_human16.toml"))
        self.assertEqual(sim.step(1.0), round(1.0 / sim.time_step))
        o = sim.observation()
        self.assertAlmostEqual(o["time"], 1.0, places=9)
        self.assertIn("left_knee", o["joint_angles"])
        self.assertEqual(set(o["joint_angles"]), set(o["joint_rates"]))
        self.assertFalse(o["fallen"])
        snap = sim.snapshot()
        v0 = o["com_velocity"][0]
        sim.push((300.0, 0.0), 0.2)
        sim.step(0.2)
        self.assertGreater(sim.observation()["com_velocity"][0], v0 + 0.3)
        sim.step(2.0)
        pushed = sim.state_hash()
        sim.restore(snap)
        self.assertAlmostEqual(sim.time, 1.0, places=9)
        sim.push((300.0, 0.0), 0.2)
        sim.step(2.2)
        self.assertEqual(sim.state_hash(), pushed)

    def test_act_sets_the_targets_steps_once_and_returns_the_effort(self):
        sim = biped2d.Simulation(str(ROOT / "scenarios" / "walk_biped7.toml"))
        n = len(sim.joint_names)
        twin = biped2d.Simulation(str(ROOT / "scenarios" / "walk_biped7.toml"))
        action = [0.5] * (n - 1) + [3.0]  # the last is clipped to 1
        v, effort = sim.act(action, 0.2)
        twin.set_targets([0.1] * (n - 1) + [0.2])
        twin.step()
        self.assertEqual(sim.state_hash(), twin.state_hash())
        self.assertEqual(v, twin.observation_vector())
        self.assertAlmostEqual(effort, (0.25 * (n - 1) + 1.0) / n)
        self.assertEqual(len(v), 7 + 2 * n)

    def test_gait_and_speed_commands(self):
        sim = biped2d.Simulation(str(ROOT / "scenarios" / "walk_human16.toml"))
        self.assertTrue(sim.set_speed(0.8), "the walk takes speed commands")
        sim.set_gait("run")
        self.assertFalse(sim.set_speed(0.5), "the run takes none")
        sim.set_gait("in_place")
        self.assertTrue(sim.set_speed(0.5))
        sim.step(0.1)
        self.assertEqual(sim.observation()["gait"], "in_place")


if __name__ == "__main__":
    unittest.main()
