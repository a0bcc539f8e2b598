#!/usr/bin/python3
"""evaluate_robustness: the grid's families and rows, the reference heading law, a best-verified CPG
alone run without its stale policy, the same numbers with 1 and 2 threads, bad flags refused."""
import json
import os
import shutil
import subprocess
import tempfile
import unittest

import rostest

from trainer_proc import find_node  # the executables of this package (devel/lib/asc_fish)

HERE = os.path.dirname(os.path.abspath(__file__))
CONFIG = os.path.join(HERE, "..", "..", "config")
FAMILIES = ["all", "nominal", "fluid", "kp", "mass", "current", "heading", "delay", "noise"]


def run(*args):
    p = subprocess.run([find_node("evaluate_robustness")] + list(args), stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, universal_newlines=True, timeout=240)
    return p.returncode, p.stdout


class EvaluateRobustness(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="evaluate_robustness_")
        # Task 1 and a results folder holding the hand gait (72 episodes of about 21 s: seconds).
        cls.task = os.path.join(CONFIG, "task1.yaml")
        cls.results = os.path.join(cls.dir, "hand")
        os.makedirs(cls.results)
        shutil.copy(os.path.join(CONFIG, "cpg_hand_gait.yaml"), os.path.join(cls.results, "cpg_params.yaml"))

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def grid(self, name, *extra):
        out = os.path.join(self.dir, name + ".json")
        rc, text = run("--task", self.task, "--results", self.results, "--label", "hand", "--grid",
                       "--json", out, *extra)
        self.assertEqual(rc, 0, text)
        with open(out) as f:
            return json.load(f), text

    def test_grid_with_the_heading_law_and_thread_invariance(self):
        one, text = self.grid("one", "--feedback", "0.1", "--threads", "1")
        two, _ = self.grid("two", "--feedback", "0.1", "--threads", "2")
        self.assertEqual(one, two, "the numbers depend on the thread count")
        controllers = sorted({r["controller"] for r in one["summary"]})
        self.assertEqual(controllers, ["hand", "hand_cpg_heading_law"])
        self.assertEqual(len(one["worlds"]), 2 * 36)
        fams = [r["family"] for r in one["summary"] if r["controller"] == "hand"]
        self.assertEqual(fams, FAMILIES)
        by = {(r["controller"], r["family"]): r for r in one["summary"]}
        self.assertEqual(by[("hand", "all")]["worlds"], 36)
        # Started 5-10 deg off, the open-loop gait ends farther from the goal than with the law.
        self.assertLess(by[("hand_cpg_heading_law", "heading")]["deviation_median_pct"],
                        by[("hand", "heading")]["deviation_median_pct"])
        self.assertIn("task", text)

    def test_a_cpg_alone_result_runs_without_its_policy(self):
        with open(os.path.join(self.results, "summary.json"), "w") as f:
            json.dump({"final_uses_compensator": False}, f)
        # A policy.bin that is not one: were it loaded, the run would fail naming it.
        with open(os.path.join(self.results, "policy.bin"), "w") as f:
            f.write("stale")
        try:
            d, text = self.grid("cpg_alone", "--threads", "2")
            self.assertIn("final_uses_compensator false", text)
            self.assertEqual({r["controller"] for r in d["summary"]}, {"hand"})
        finally:
            os.remove(os.path.join(self.results, "summary.json"))
            os.remove(os.path.join(self.results, "policy.bin"))

    def test_bad_flags_are_refused_naming_them(self):
        for args, needle in ((["--feedback", "-1"], "--feedback"), (["--feedback", "abc"], "--feedback"),
                             (["--threads", "0"], "--threads"), ([], "exactly one of --grid")):
            rc, text = run("--task", self.task, "--results", self.results, *args)
            self.assertEqual(rc, 2, text)
            self.assertIn(needle, text)
        rc, text = run("--task", self.task, "--results", os.path.join(self.dir, "nope"), "--grid")
        self.assertEqual(rc, 1, text)
        self.assertIn("nope", text)


if __name__ == "__main__":
    rostest.rosrun("asc_fish", "evaluate_robustness", EvaluateRobustness)
