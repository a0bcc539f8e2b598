#!/usr/bin/python3
"""fish_markers must refuse to start on a bad parameter, naming it and the value."""
import os
import subprocess
import unittest

import rostest


def find_node(name):
    for d in os.environ.get("CMAKE_PREFIX_PATH", "").split(":"):
        cand = os.path.join(d, "lib", "asc_fish", name)
        if os.path.exists(cand):
            return cand
    raise RuntimeError("cannot find node executable " + name)


class FishMarkersBadParams(unittest.TestCase):
    runs = 0

    def assert_refused(self, needle, *params):
        FishMarkersBadParams.runs += 1
        args = [find_node("fish_markers"), "__name:=bad_markers_%d_%d" % (os.getpid(), FishMarkersBadParams.runs)]
        p = subprocess.run(args + ["_%s" % q for q in params], capture_output=True, text=True, timeout=30)
        out = p.stdout + p.stderr
        self.assertNotEqual(p.returncode, 0, out)
        self.assertIn(needle, out)

    def test_negative_rate(self):
        self.assert_refused("rate", "rate:=-1.0")

    def test_zero_reach_radius(self):
        self.assert_refused("reach_radius", "reach_radius:=0.0")

    def test_wrong_number_of_link_lengths(self):
        self.assert_refused("link_lengths", "link_lengths:=[0.3, 0.1]")

    def test_negative_link_length(self):
        self.assert_refused("link_lengths", "link_lengths:=[0.291, -0.062, 0.062, 0.062, 0.137]")


if __name__ == "__main__":
    rostest.rosrun("asc_fish", "fish_markers_bad_params", FishMarkersBadParams)
