"""Push maps and sweeps from Python, here and as Ray tasks on a local Ray, equal to ``biped2d
pushmap``'s and ``biped2d sweep``'s: the same cells and points, bit for bit. Needs
``pip install "./python[ray]"``."""

import json
import pathlib
import subprocess
import tempfile
import unittest

import ray

import biped2d
from test_biped2d import ROOT, cli

def cli_json(*args):
    """What ``biped2d ARGS --out FILE.json`` writes, as a dict."""
    with tempfile.TemporaryDirectory() as d:
        out = pathlib.Path(d) / "out.json"
        subprocess.run([cli(), *args, "--out", str(out)], check=True, capture_output=True,
                       text=True)
        return json.loads(out.read_text())


OPTIONS = {"durations": (0.1, 0.2), "phases": 2, "max_force": 1200.0, "force_step": 150.0,
           "point": (0.0, 0.24)}


class OverRay(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)

    @classmethod
    def tearDownClass(cls):
        ray.shutdown()

    def test_a_push_map_over_ray_equals_the_command_lines(self):
        scenario = ROOT / "scenarios" / "walk_biped7.toml"
        expected = cli_json("pushmap", str(scenario), "--durations", "0.1,0.2", "--phases", "2",
                            "--max-force", "1200", "--force-step", "150", "--point", "0,0.24")
        over_ray = biped2d.push_map(scenario, ray=True, chunks=7, **OPTIONS)
        here = biped2d.push_map(scenario, **OPTIONS)
        for got in (over_ray, here):
            self.assertEqual(got["cells"], expected["cells"])
            self.assertEqual(got["runs"], expected["runs"])
            self.assertEqual(got["point"], [0.0, 0.24])
        self.assertEqual(len(expected["cells"]), 8)
        self.assertTrue(any(c["first_fall"] for c in expected["cells"]), "the map finds falls")

    def test_bad_options_raise(self):
        with self.assertRaises(ValueError):
            biped2d.push_map(ROOT / "scenarios" / "walk_biped7.toml", phases=0)

    def test_a_sweep_over_ray_equals_the_command_lines(self):
        scenario = ROOT / "scenarios" / "slope_down.toml"
        expected = cli_json("sweep", str(scenario), "--param", "terrain.angle_deg", "--from",
                            "-25", "--to", "0", "--step", "5")
        over_ray = biped2d.sweep(scenario, "terrain.angle_deg", -25, 0, 5, ray=True, chunks=4)
        here = biped2d.sweep(scenario, "terrain.angle_deg", -25, 0, 5)
        for got in (over_ray, here):
            self.assertEqual(got["param"], "terrain.angle_deg")
            self.assertEqual(got["points"], expected["points"])
        self.assertEqual([p["value"] for p in expected["points"]], [-25, -20, -15, -10, -5, 0])
        falls = [p["fell"] for p in expected["points"]]
        self.assertTrue(any(falls) and not all(falls), "the sweep finds the slope it falls on")

    def test_a_sweep_of_a_key_that_cannot_be_set_raises_before_any_run(self):
        scenario = ROOT / "scenarios" / "push.toml"
        with self.assertRaises(biped2d.ScenarioError) as caught:
            biped2d.sweep(scenario, "push[0].force", 0, 300, 100, ray=True)
        self.assertEqual(caught.exception.key, "push[0].force")
        self.assertIn("push.toml", caught.exception.file)
        with self.assertRaises(biped2d.ScenarioError) as caught:
            biped2d.sweep(scenario, "duration", 5, 1, 1)
        self.assertEqual(caught.exception.key, "duration")
        self.assertIn("push.toml", caught.exception.file)


if __name__ == "__main__":
    unittest.main()
