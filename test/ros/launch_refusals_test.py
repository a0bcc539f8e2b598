#!/usr/bin/env python3
"""What the top-level launch files refuse, each with one line that says why.

- run.launch before any training: the missing results folder, the train.launch command that fills
  it and controller:=hand (fish_goal, required), and no other node's error;
- an argument the launch file does not declare (launch_check; roslaunch would ignore it);
- run.launch driver:=maestro without a named controller.
"""
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import unittest

import rostest

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", ".."))


def refused(*args, env=None):
    """Runs roslaunch (it must stop by itself) and returns its FATAL lines and the output.

    Two refusals may both apply (run.launch driver:=maestro without a results folder: fish_goal's
    missing file and launch_check's missing controller choice); each test looks for its own line."""
    p = subprocess.Popen(["roslaunch", "asc_fish"] + list(args), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         text=True, env=env)
    try:
        out, _ = p.communicate(timeout=90)
    except subprocess.TimeoutExpired:
        p.send_signal(signal.SIGINT)
        out, _ = p.communicate(timeout=30)
        raise AssertionError("roslaunch %s did not stop by itself within 90 s:\n%s" % (args, out))
    fatal = [l for l in out.splitlines() if "[FATAL]" in l]
    assert fatal, "roslaunch %s was not refused:\n%s" % (args, out)
    return "\n".join(fatal), out


class LaunchRefusals(unittest.TestCase):
    def test_unknown_arguments_are_named(self):
        line, _ = refused("run.launch", "controller:=hand", "parms_file:=/tmp/x.yaml")
        self.assertIn("run.launch has no argument 'parms_file'", line)
        line, _ = refused("train.launch", "tsk:=task2", "record:=false")
        self.assertIn("train.launch has no argument 'tsk'", line)
        line, _ = refused("sim.launch", "mdoe:=lockstep")
        self.assertIn("sim.launch has no argument 'mdoe'", line)

    def test_a_real_fish_needs_a_named_controller(self):
        # The default results folder exists (an old run's), so only the missing choice can refuse.
        home = tempfile.mkdtemp(prefix="asc_fish_home_")
        old_run = os.path.join(home, ".ros", "asc_fish_results", "task1_seed1")
        os.makedirs(old_run)
        shutil.copy(os.path.join(ROOT, "config", "cpg_hand_gait.yaml"), os.path.join(old_run, "cpg_params.yaml"))
        open(os.path.join(old_run, "policy.bin"), "wb").close()
        line, _ = refused("run.launch", "driver:=maestro", "port:=/nonexistent/ttyACM0", env=dict(os.environ, HOME=home))
        self.assertIn("driver:=maestro", line)
        for a in ("controller", "results_dir", "params_file"):
            self.assertIn(a, line)

    def test_missing_results_folder_is_one_clear_line(self):
        missing = os.path.join(tempfile.mkdtemp(prefix="asc_fish_"), "task1_seed1")
        line, out = refused("run.launch", "driver:=sim", "results_dir:=" + missing)
        # The controllers wait for their files (~file_wait) instead of adding errors of their own.
        others = [l for l in out.splitlines() if "[FATAL]" in l and ("cpg_global" in l or "sac_compensator" in l)]
        self.assertEqual(others, [], out)
        for want in (missing, "roslaunch asc_fish train.launch task:=task1", "controller:=hand"):
            self.assertIn(want, line)
        self.assertNotIn("[ERROR]", out)
        print(line)


if __name__ == "__main__":
    rostest.rosrun("asc_fish", "launch_refusals", LaunchRefusals, sys.argv)
