#!/usr/bin/env python3
"""A package of a user links asc_fish with its own default flags and trains SAC without crashing.

asc_fish_core is compiled with -mavx2 -mfma when the machine has them, which changes the alignment
and layout of Eigen's fixed-size types in its public headers. A downstream program built without
them crashed (double free) until the package exported the flags (cmake/asc_fish-extras.cmake.in).
This test configures test/downstream/ against the devel space in a temporary folder, builds it
with the default flags, and runs it.
"""
import os
import subprocess
import sys
import tempfile
import unittest

import rostest

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", ".."))


class DownstreamBuild(unittest.TestCase):
    def test_default_flags_program_trains_sac(self):
        build = tempfile.mkdtemp(prefix="asc_fish_downstream_")
        env = dict(os.environ, PATH="/usr/bin:/bin:" + os.environ.get("PATH", ""), CXXFLAGS="")
        for cmd in (["cmake", "-S", os.path.join(ROOT, "test", "downstream"), "-B", build,
                     "-DCMAKE_BUILD_TYPE=Release", "-DPYTHON_EXECUTABLE=/usr/bin/python3"],
                    ["cmake", "--build", build, "-j1"]):
            p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env, timeout=600)
            self.assertEqual(p.returncode, 0, " ".join(cmd) + "\n" + p.stdout[-4000:])
        p = subprocess.run([os.path.join(build, "downstream_pendulum")], stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True, timeout=300)
        print(p.stdout)
        self.assertEqual(p.returncode, 0, "the downstream program failed (exit %d):\n%s" % (p.returncode, p.stdout))
        self.assertIn("downstream: trained 600 steps", p.stdout)


if __name__ == "__main__":
    rostest.rosrun("asc_fish", "downstream_build", DownstreamBuild, sys.argv)
