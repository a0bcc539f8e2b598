#!/usr/bin/python3
"""evaluate_robustness: the grid's families and rows, the reference heading law, a best-verified CPG
alone run without its stale policy, the same numbers with 1 and 2 threads, bad flags refused."""
import json
import os
import random
import shutil
import struct
import subprocess
import tempfile
import unittest

import rostest

from trainer_proc import find_node  # the executables of this package (devel/lib/asc_fish)

HERE = os.path.dirname(os.path.abspath(__file__))
CONFIG = os.path.join(HERE, "..", "..", "config")
FAMILIES = ["all", "nominal", "fluid", "kp", "mass", "current", "heading", "delay", "noise"]


def write_policy(path, prior, mirror=(), hidden=(2, 2), k_l=0.02, seed=3):
    """A SAC policy file of the track observation (docs/sac.md, "Policy file"): version 4 when it
    has a prior, 3 otherwise; random parameters, so its network's output is not 0."""
    obs, act = 3, 4
    def count(sizes):
        return sum(a * b + b for a, b in zip(sizes, sizes[1:]))
    n = count([obs, *hidden, 2 * act]) + 4 * count([obs + act, *hidden, 1]) + 1
    rng = random.Random(seed)
    b = b"ASCFPOL\0" + struct.pack("<I", 4 if prior else 3)
    b += struct.pack("<I", 3) + b"sac" + struct.pack("<III", obs, act, len(hidden))
    b += struct.pack("<" + "I" * len(hidden), *hidden) + struct.pack("<I", 4) + b"tanh"
    b += struct.pack("<Q", len(mirror)) + struct.pack("<" + "d" * len(mirror), *mirror)
    if prior:
        b += struct.pack("<Q", len(prior)) + struct.pack("<" + "d" * len(prior), *prior)
    b += struct.pack("<d", k_l) + struct.pack("<Q", n)
    b += struct.pack("<" + "d" * n, *[rng.gauss(0.0, 1.0) for _ in range(n)])
    h = 1469598103934665603  # binary_io.cpp's fnv1a start value
    for c in b:
        h = ((h ^ c) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    with open(path, "wb") as f:
        f.write(b + struct.pack("<Q", h))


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

    def test_the_prior_alone_is_the_policy_with_its_network_zeroed(self):
        # A policy whose prior is the course law -0.1 * course error at K_l 0.02 (coursePrior), on
        # top of a random network that steers the fish off (it reaches no world). --prior-only
        # zeroes the network: what is left reaches every world, as the clipped course law does, and
        # ends within 0.5 % of it in each.
        folder = os.path.join(self.dir, "with_prior")
        shutil.copytree(self.results, folder)
        write_policy(os.path.join(folder, "policy.bin"), prior=(0.0, 0.0, -5.0))
        with open(os.path.join(folder, "summary.json"), "w") as f:
            json.dump({"final_uses_compensator": True}, f)
        out = os.path.join(self.dir, "prior.json")
        rc, text = run("--task", self.task, "--results", folder, "--label", "p", "--grid", "--prior-only",
                       "--feedback", "0.1", "--feedback-law", "course", "--threads", "2", "--json", out)
        self.assertEqual(rc, 0, text)
        with open(out) as f:
            d = json.load(f)
        by = {(r["controller"], r["family"]): r for r in d["summary"]}
        self.assertEqual({r["controller"] for r in d["summary"]}, {"p", "p_prior_only", "p_cpg_course_law"})
        self.assertEqual(by[("p_prior_only", "all")]["success_rate"], 1.0)
        self.assertEqual(by[("p_cpg_course_law", "all")]["success_rate"], 1.0)
        self.assertEqual(by[("p", "all")]["success_rate"], 0.0, "the random network should steer the fish off")
        rows = {(r["controller"], r["world"]): r["deviation_pct"] for r in d["worlds"]}
        worlds = [w for (c, w) in rows if c == "p"]
        self.assertLess(max(abs(rows[("p_cpg_course_law", w)] - rows[("p_prior_only", w)]) for w in worlds), 0.5)
        # A policy without a prior, or a folder without a policy, is refused naming the flag.
        write_policy(os.path.join(folder, "policy.bin"), prior=None)
        rc, text = run("--task", self.task, "--results", folder, "--grid", "--prior-only")
        self.assertEqual(rc, 1, text)
        self.assertIn("--prior-only", text)
        self.assertIn("has no prior", text)
        rc, text = run("--task", self.task, "--results", self.results, "--grid", "--prior-only")
        self.assertEqual(rc, 1, text)
        self.assertIn("--prior-only", text)
        shutil.rmtree(folder)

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
