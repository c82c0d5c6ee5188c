"""Push maps from Python, locally and as Ray tasks on a local Ray, equal to ``biped2d
pushmap``'s: the same cells, bit for bit. Needs ``pip install "./python[ray]"``."""

import json
import pathlib
import subprocess
import tempfile
import unittest

import ray

import biped2d
from test_biped2d import ROOT, cli

OPTIONS = {"durations": (0.1, 0.2), "phases": 2, "max_force": 1200.0, "force_step": 150.0,
           "point": (0.0, 0.24)}


class PushMaps(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)

    @classmethod
    def tearDownClass(cls):
        ray.shutdown()

    def test_a_push_map_over_ray_equals_the_command_lines(self):
        scenario = ROOT / "scenarios" / "walk_biped7.toml"
        with tempfile.TemporaryDirectory() as d:
            out = pathlib.Path(d) / "map.json"
            subprocess.run(
                [cli(), "pushmap", str(scenario), "--durations", "0.1,0.2", "--phases", "2",
                 "--max-force", "1200", "--force-step", "150", "--point", "0,0.24",
                 "--out", str(out)],
                check=True, capture_output=True, text=True)
            expected = json.loads(out.read_text())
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


if __name__ == "__main__":
    unittest.main()
