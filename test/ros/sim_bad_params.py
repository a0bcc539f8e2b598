#!/usr/bin/python3
"""mujoco_fish_sim must refuse to start on a bad parameter or a missing model, naming it."""
import os
import subprocess
import unittest

import rostest


def find_node(name):
    # The node lives in the catkin devel space next to this package's libraries.
    for d in os.environ.get("CMAKE_PREFIX_PATH", "").split(":"):
        cand = os.path.join(d, "lib", "asc_fish", name)
        if os.path.exists(cand):
            return cand
    raise RuntimeError("cannot find node executable " + name)


class SimBadParams(unittest.TestCase):
    runs = 0

    def run_node(self, *params):
        node = find_node("mujoco_fish_sim")
        # A fresh node name each time: private parameters given as _name:=value stay on the server.
        SimBadParams.runs += 1
        args = [node, "__name:=bad_sim_%d_%d" % (os.getpid(), SimBadParams.runs)] + ["_%s" % p for p in params]
        p = subprocess.run(args, capture_output=True, text=True, timeout=30)
        return p.returncode, p.stdout + p.stderr

    def assert_refused(self, needle, *params):
        rc, out = self.run_node(*params)
        self.assertNotEqual(rc, 0, out)
        self.assertIn(needle, out)

    def test_negative_control_period(self):
        self.assert_refused("control_period", "control_period:=-0.02")

    def test_unknown_mode(self):
        self.assert_refused("mode", "mode:=turbo")

    def test_lockstep_without_sim_time(self):
        self.assert_refused("use_sim_time", "mode:=lockstep")

    def test_period_not_a_multiple_of_timestep(self):
        self.assert_refused("whole multiple", "control_period:=0.021")

    def test_missing_model(self):
        self.assert_refused("/no/such/fish.xml", "model_path:=/no/such/fish.xml")

    def test_wrong_type(self):
        self.assert_refused("real_time_factor", "real_time_factor:=fast")


if __name__ == "__main__":
    rostest.rosrun("asc_fish", "sim_bad_params", SimBadParams)
