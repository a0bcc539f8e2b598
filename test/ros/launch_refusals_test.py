#!/usr/bin/env python3
"""What the top-level launch files refuse, each with one line that says why.

- an argument the launch file does not declare (launch_check; roslaunch would ignore it): named
  first and alone, while roslaunch reads the file, before any node starts (on a fresh checkout,
  run.launch controler:=hand is not told "no trained controller");
- run.launch before any training: the missing results folder, the train.launch command that fills
  it and controller:=hand (fish_goal, required), and no other node's error;
- run.launch driver:=maestro without a named controller;
- run.launch's on_done and tank (fish_goal), named.
"""
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import unittest

import rostest

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", ".."))


def fresh_home():
    """A HOME without results: a fresh checkout's."""
    return dict(os.environ, HOME=tempfile.mkdtemp(prefix="asc_fish_home_"))


def refusals(out):
    """The lines that refuse: a node's FATAL line, launch_check's, roslaunch's own exception."""
    return [l for l in out.splitlines() if "[FATAL]" in l or "[launch_check]" in l or "RLException" in l]


def refused(*args, env=None):
    """Runs roslaunch (it must stop by itself) and returns its refusal lines and the output."""
    p = subprocess.Popen(["roslaunch", "asc_fish"] + list(args), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         text=True, env=env)
    try:
        out, _ = p.communicate(timeout=90)
    except subprocess.TimeoutExpired:
        p.send_signal(signal.SIGINT)
        out, _ = p.communicate(timeout=30)
        raise AssertionError("roslaunch %s did not stop by itself within 90 s:\n%s" % (args, out))
    lines = refusals(out)
    assert lines, "roslaunch %s was not refused:\n%s" % (args, out)
    return "\n".join(lines), out


def refused_first_by_launch_check(test, args, want):
    """The call is refused by launch_check, first, before any node starts."""
    line, out = refused(*args, env=fresh_home())
    first = refusals(out)[0]
    test.assertIn("[launch_check]", first, out)
    test.assertIn(want, first, out)
    test.assertNotIn("[FATAL]", out)  # no node said anything: none was started
    test.assertNotIn("process[", out)
    return first


class LaunchRefusals(unittest.TestCase):
    def test_a_typo_is_named_first(self):
        # On a fresh checkout fish_goal would refuse run.launch for its missing trained controller:
        # the misspelt argument that made the user miss controller:=hand is what they are told.
        first = refused_first_by_launch_check(self, ["run.launch", "driver:=sim", "controler:=hand"],
                                              "run.launch has no argument 'controler' (did you mean 'controller'?)")
        self.assertNotIn("no trained controller", first)
        print(first)
        refused_first_by_launch_check(self, ["run.launch", "controller:=hand", "parms_file:=/tmp/x.yaml"],
                                      "run.launch has no argument 'parms_file' (did you mean 'params_file'?)")
        # Every launch file a user starts directly (docs/ and README name each).
        for launch, typo in (("train.launch", "tsk:=task2"), ("view.launch", "rvis:=true"), ("sim.launch", "mdoe:=lockstep"),
                             ("record.launch", "dri:=/tmp"), ("graph_episode.launch", "polcy_file:=x"),
                             ("cpg_global.launch", "trigger_:=state"), ("sac_compensator.launch", "algo:=sac"),
                             ("servo_driver.launch", "prot:=/dev/null"), ("tank.launch", "time_scal:=2"),
                             ("servo_mux.launch", "confg:=x.yaml")):
            refused_first_by_launch_check(self, [launch, typo],
                                          "%s has no argument '%s'" % (launch, typo.split(":=")[0]))

    def test_a_real_fish_needs_a_named_controller(self):
        # The default results folder exists (an old run's), so only the missing choice can refuse.
        home = tempfile.mkdtemp(prefix="asc_fish_home_")
        old_run = os.path.join(home, ".ros", "asc_fish_results", "task1_seed1")
        os.makedirs(old_run)
        shutil.copy(os.path.join(ROOT, "config", "cpg_hand_gait.yaml"), os.path.join(old_run, "cpg_params.yaml"))
        open(os.path.join(old_run, "policy.bin"), "wb").close()
        line, out = refused("run.launch", "driver:=maestro", "port:=/nonexistent/ttyACM0", env=dict(os.environ, HOME=home))
        self.assertIn("[launch_check]", line)
        self.assertNotIn("process[", out)  # refused before the servo driver opens anything
        self.assertIn("driver:=maestro", line)
        for a in ("controller", "results_dir", "params_file"):
            self.assertIn(a, line)

    def test_missing_results_folder_is_one_clear_line(self):
        missing = os.path.join(tempfile.mkdtemp(prefix="asc_fish_"), "task1_seed1")
        line, out = refused("run.launch", "driver:=sim", "results_dir:=" + missing)
        # The controllers wait for their files (~file_wait) instead of adding errors of their own.
        # By the node that logged it: under load roslaunch's "process[cpg_global-3]: started" may share
        # a line with fish_goal's own FATAL.
        others = re.findall(r"\[FATAL\] \[[\d.]+\]: /(?:cpg_global|sac_compensator)\b.*", out)
        self.assertEqual(others, [], out)
        for want in (missing, "roslaunch asc_fish train.launch task:=task1", "controller:=hand"):
            self.assertIn(want, line)
        self.assertNotIn("[ERROR]", out)
        print(line)

    def test_on_done_and_tank_are_named(self):
        for args, want in ((["on_done:=foo"], "on_done = 'foo' must be stop, hold or continue"),
                           (["tank:=0 5 -1"], "tank = '0 5 -1' must be four numbers"),
                           (["tank:=5 0 -1 1"], "x_min < x_max"),
                           (["tank:=-1 5 -1 1", "fence_margin:=1.5"], "fence_margin = 1.5 leaves nothing"),
                           (["tank:=-1 3 -1 1"], "target 1 (4, 0) is not inside the tank")):
            line, out = refused("run.launch", "controller:=hand", *args, env=fresh_home())
            self.assertIn("fish_goal", line)
            self.assertIn(want, line)
            self.assertNotIn("no trained controller", out)
        # A bad on_done on a fresh checkout is named before the missing controller.
        line, _ = refused("run.launch", "on_done:=foo", env=fresh_home())
        self.assertIn("on_done = 'foo'", line)
        self.assertNotIn("does not exist", line)


if __name__ == "__main__":
    rostest.rosrun("asc_fish", "launch_refusals", LaunchRefusals, sys.argv)
