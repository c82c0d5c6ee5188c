"""A push map and a sweep on a Ray cluster reached by its address (a head node started here
with ``ray start --head``, as on a cluster's head machine), equal to the runs in this process.
Needs ``pip install "./python[ray]"``."""

import pathlib
import socket
import subprocess
import sys
import unittest

import ray

import biped2d
from test_biped2d import ROOT

RAY = pathlib.Path(sys.executable).parent / "ray"


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class ClusterAddress(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        ray.shutdown()  # whatever Ray an earlier test left, this one connects by address
        cls.address = f"127.0.0.1:{free_port()}"
        subprocess.run(
            [str(RAY), "start", "--head", f"--port={cls.address.split(':')[1]}", "--num-cpus=2",
             "--include-dashboard=false", "--disable-usage-stats"],
            check=True, capture_output=True, text=True)

    @classmethod
    def tearDownClass(cls):
        ray.shutdown()
        subprocess.run([str(RAY), "stop", "--force"], check=True, capture_output=True)

    def test_runs_on_a_cluster_by_address_equal_the_local_ones(self):
        scenario = ROOT / "scenarios" / "slope_down.toml"
        on_cluster = biped2d.sweep(scenario, "terrain.angle_deg", -20, 0, 10, ray=self.address)
        self.assertEqual(ray.get_runtime_context().gcs_address.split(":")[1],
                         self.address.split(":")[1])
        self.assertEqual(ray.cluster_resources().get("CPU"), 2.0)
        here = biped2d.sweep(scenario, "terrain.angle_deg", -20, 0, 10)
        self.assertEqual(on_cluster["points"], here["points"])
        options = {"durations": (0.2,), "phases": 2, "max_force": 900.0, "force_step": 150.0,
                   "point": (0.0, 0.24)}
        walk = ROOT / "scenarios" / "walk_biped7.toml"
        self.assertEqual(biped2d.push_map(walk, ray=self.address, **options)["cells"],
                         biped2d.push_map(walk, **options)["cells"])


if __name__ == "__main__":
    unittest.main()
