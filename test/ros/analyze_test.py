#!/usr/bin/python3
"""scripts/analyze on a bag and on results folders that this test writes itself, in the formats of
docs/formats.md; the expected numbers are computed here, independently of the script."""
import csv
import importlib.machinery
import importlib.util
import json
import math
import os
import shutil
import subprocess
import tempfile
import unittest

import numpy as np
import rosbag
import rospy
import rostest
from geometry_msgs.msg import PointStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "scripts", "analyze")
DT = 0.02
# Joint motion of the synthetic episodes: q_j = A_j sin(w t - j phi), effort_j = K_j * dq_j, so the
# power sum_j K_j dq_j^2 integrates over whole periods to sum_j K_j A_j^2 w^2 T / 2.
AMP = np.array([0.2, 0.3, 0.4, 0.5])
GAIN = np.array([0.5, 0.4, 0.3, 0.2])
FREQ = 1.0
W = 2 * math.pi * FREQ
PHI = 0.8
COLUMNS = "t,x,y,yaw,q1,q2,q3,q4,dq1,dq2,dq3,dq4,tau1,tau2,tau3,tau4,energy,cmd1,cmd2,cmd3,cmd4"


def load_module():
    loader = importlib.machinery.SourceFileLoader("analyze_script", SCRIPT)
    spec = importlib.util.spec_from_loader("analyze_script", loader)
    mod = importlib.util.module_from_spec(spec)
    loader.exec_module(mod)
    return mod


def joints_at(t):
    ph = W * t - PHI * np.arange(4)
    q = AMP * np.sin(ph)
    dq = AMP * W * np.cos(ph)
    return q, dq, GAIN * dq


def swim(duration, v, sway=0.0):
    """Samples (t, x, y, yaw, q, dq, tau) of a fish swimming along +x at speed v."""
    out = []
    for k in range(int(round(duration / DT)) + 1):
        t = k * DT
        q, dq, tau = joints_at(t)
        out.append((t, v * t, sway * math.sin(W * t), 0.0, q, dq, tau))
    return out


def write_bag(path, samples, targets, t0=5.0):
    with rosbag.Bag(path, "w") as bag:
        stamp0 = rospy.Time.from_sec(t0)
        for n, tg in enumerate(targets):
            m = PointStamped()
            m.header.frame_id = "world"
            m.header.stamp = stamp0
            m.point.x, m.point.y = tg
            bag.write("/fish/target", m, stamp0)
            bag.write("/fish/target", m, stamp0)  # latched republish: the same target again
        for t, x, y, yaw, q, dq, tau in samples:
            stamp = rospy.Time.from_sec(t0 + t)
            o = Odometry()
            o.header.stamp = stamp
            o.header.frame_id = "world"
            o.pose.pose.position.x, o.pose.pose.position.y = x, y
            o.pose.pose.orientation.z, o.pose.pose.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
            bag.write("/fish/odom", o, stamp)
            j = JointState()
            j.header.stamp = stamp
            j.name = ["joint4", "joint3", "joint2", "joint1"]  # any order: matched by name
            j.position, j.velocity, j.effort = (list(a[::-1]) for a in (q, dq, tau))
            bag.write("/fish/joint_states", j, stamp)


def write_trajectory(path, samples):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    energy = 0.0
    with open(path, "w") as f:
        f.write(COLUMNS + "\n")
        prev = None
        for t, x, y, yaw, q, dq, tau in samples:
            if prev is not None:
                energy += np.sum(np.abs(tau * dq)) * (t - prev)  # a right-Riemann sum, like the simulator
            prev = t
            row = [t, x, y, yaw] + list(q) + list(dq) + list(tau) + [energy] + list(q)
            f.write(",".join(repr(float(v)) for v in row) + "\n")
    return energy


def run(*args):
    p = subprocess.run(["/usr/bin/python3", SCRIPT] + list(args), capture_output=True, text=True, timeout=120)
    return p.returncode, p.stdout + p.stderr


def read_metrics(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def assert_png(case, path, min_side=200):
    import matplotlib.image as mpimg
    case.assertTrue(os.path.isfile(path), path)
    img = mpimg.imread(path)
    case.assertGreater(min(img.shape[:2]), min_side)
    case.assertGreater(float(np.var(img[..., :3])), 1e-4, path + " is blank")


class BodyPoints(unittest.TestCase):
    def test_straight_body_lies_behind_the_nose(self):
        mod = load_module()
        pts = mod.body_points(1.0, 2.0, 0.0, [0, 0, 0, 0])
        np.testing.assert_allclose(pts[:, 1], 2.0)
        np.testing.assert_allclose(pts[:, 0], 1.0 - np.cumsum([0, 0.291, 0.062, 0.062, 0.062, 0.137]), atol=1e-12)

    def test_joint_angles_bend_the_links_behind_them(self):
        mod = load_module()
        pts = mod.body_points(0.0, 0.0, math.pi / 2, [math.pi / 2, 0, 0, 0])
        # Heading +y: the head lies along -y; joint1 turns the rest of the body by +90 deg, along +x.
        np.testing.assert_allclose(pts[1], [0.0, -0.291], atol=1e-12)
        np.testing.assert_allclose(pts[-1], [0.062 * 3 + 0.137, -0.291], atol=1e-12)


class AnalyzeBag(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="analyze_bag_")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def test_metrics_from_a_bag(self):
        # 10 s at 0.2 m/s toward (4, 0) with sideways sway: 2 m of progress, half way there.
        bag = os.path.join(self.dir, "episode.bag")
        write_bag(bag, swim(10.0, 0.2, sway=0.03), [(4.0, 0.0)])
        rc, out = run("--bag", bag, "--out", self.dir)
        self.assertEqual(rc, 0, out)
        rows = read_metrics(os.path.join(self.dir, "metrics.csv"))
        self.assertEqual(len(rows), 1)
        m = rows[0]
        energy = np.sum(GAIN * AMP ** 2) * W ** 2 * 10.0 / 2  # exact over 10 whole periods
        end = np.array([2.0, 0.03 * math.sin(W * 10.0)])
        progress = 4.0 - np.linalg.norm(np.array([4.0, 0.0]) - end)
        # to round-off: bag stamps are whole nanoseconds
        self.assertAlmostEqual(float(m["energy_j"]), energy, delta=1e-9 * energy)
        self.assertAlmostEqual(float(m["speed_mps"]), progress / 10.0, places=9)
        self.assertAlmostEqual(float(m["energy_per_m"]), energy / progress, delta=1e-9 * energy / progress)
        self.assertAlmostEqual(float(m["deviation_pct"]), np.linalg.norm(end - [4.0, 0.0]) / 4.0 * 100, places=9)
        self.assertEqual(m["success"], "0")
        self.assertAlmostEqual(float(m["duration_s"]), 10.0, places=6)
        assert_png(self, os.path.join(self.dir, "motion_sequence.png"))
        with open(os.path.join(self.dir, "metrics.md")) as f:
            self.assertIn("| bag | episode.bag |", f.read())

    def test_energy_from_the_rail_meter(self):
        # A bag without /fish/energy but with the servo rail's meter (a real fish, the tank): the
        # energy is the meter's V I integrated by stamp, not the joint states' efforts; a NaN sample
        # and a negative voltage are dropped, as core PowerMeter refuses them.
        from sensor_msgs.msg import BatteryState
        bag = os.path.join(self.dir, "meter.bag")
        write_bag(bag, swim(10.0, 0.2), [(4.0, 0.0)])
        with rosbag.Bag(bag, "a") as b:
            for k in range(1001):  # 100 Hz over the 10 s, 6 V and a current ramping 1 -> 2 A
                t = k * 0.01
                m = BatteryState()
                m.header.stamp = rospy.Time.from_sec(5.0 + t)
                m.voltage, m.current = 6.0, 1.0 + t / 10.0
                if k == 300:
                    m.current = float("nan")
                if k == 301:
                    m.voltage = -6.0
                b.write("/fish/power_meter", m, m.header.stamp)
        rc, out = run("--bag", bag, "--out", self.dir)
        self.assertEqual(rc, 0, out)
        m = read_metrics(os.path.join(self.dir, "metrics.csv"))[0]
        self.assertAlmostEqual(float(m["energy_j"]), 6.0 * 1.5 * 10.0, delta=1e-6)  # linear: trapezoid exact
        traj, _ = load_module().read_bag(bag)
        self.assertEqual(traj["energy_source"], "/fish/power_meter")

    def test_episode_ends_where_the_goal_is_reached(self):
        bag = os.path.join(self.dir, "reach.bag")
        samples = swim(10.0, 0.2)
        write_bag(bag, samples, [(1.0, 0.0)])
        rc, out = run("--bag", bag, "--out", self.dir, "--reach-radius", "0.15")
        self.assertEqual(rc, 0, out)
        m = read_metrics(os.path.join(self.dir, "metrics.csv"))[0]
        k = next(i for i, s in enumerate(samples) if i > 0 and abs(1.0 - s[1]) <= 0.15)
        t_end, x_end = samples[k][0], samples[k][1]
        self.assertEqual(m["success"], "1")
        self.assertAlmostEqual(float(m["duration_s"]), t_end, places=6)
        self.assertAlmostEqual(float(m["speed_mps"]), (1.0 - (1.0 - x_end)) / t_end, places=6)
        self.assertAlmostEqual(float(m["deviation_pct"]), (1.0 - x_end) * 100, places=6)

    def test_waypoints_are_reached_in_turn(self):
        # Targets (1, 0) then (3, 0): the route is 3 m; after 10 s at 0.2 m/s the nose is at 2 m.
        bag = os.path.join(self.dir, "wp.bag")
        write_bag(bag, swim(10.0, 0.2), [(1.0, 0.0), (3.0, 0.0)])
        rc, out = run("--bag", bag, "--out", self.dir)
        self.assertEqual(rc, 0, out)
        m = read_metrics(os.path.join(self.dir, "metrics.csv"))[0]
        self.assertAlmostEqual(float(m["speed_mps"]), 2.0 / 10.0, places=9)
        self.assertAlmostEqual(float(m["deviation_pct"]), 1.0 / 3.0 * 100, places=9)
        self.assertEqual(m["success"], "0")

    def test_bag_without_target_is_refused(self):
        bag = os.path.join(self.dir, "notarget.bag")
        write_bag(bag, swim(2.0, 0.2), [])
        rc, out = run("--bag", bag, "--out", self.dir)
        self.assertEqual(rc, 2, out)
        self.assertIn("/fish/target", out)

    def test_missing_bag_is_refused(self):
        rc, out = run("--bag", os.path.join(self.dir, "nope.bag"), "--out", self.dir)
        self.assertEqual(rc, 2, out)
        self.assertIn("nope.bag", out)


class AnalyzeResults(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="analyze_results_")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def make_run(self, name, seed):
        rng = np.random.default_rng(seed)
        run_dir = os.path.join(self.dir, name)
        os.makedirs(run_dir)
        with open(os.path.join(run_dir, "task.yaml"), "w") as f:
            f.write("name: task1\nstart: {x: 0.0, y: 0.0, yaw: 0.0}\ntargets: [[4.0, 0.0]]\n"
                    "reach_radius: 0.15\ntime_limit: 40.0\nreward: {v_cap: 0.22, beta: 0.05}\n")
        e_init = write_trajectory(os.path.join(run_dir, "initial", "trajectory.csv"), swim(8.0, 0.15, 0.02))
        e_final = write_trajectory(os.path.join(run_dir, "final", "trajectory.csv"), swim(8.0, 0.25, 0.01))
        with open(os.path.join(run_dir, "episodes.csv"), "w") as f:
            f.write("episode,phase,round,module,score,speed_mps,energy_j,energy_per_m,deviation_pct,success,steps\n")
            for ep in range(30):
                phase, module = (("es0", "cpg"), ("sac1", "compensator"), ("es1", "cpg"))[ep // 10]
                score = 1.0 + 0.1 * ep + rng.normal(0, 0.05)
                f.write("%d,%s,%d,%s,%r,0.2,%r,5.0,10.0,0,2000\n" % (ep, phase, ep // 10, module, score,
                                                                    40.0 - 0.3 * ep + rng.normal(0, 0.5)))
        summary = {"initial": {"speed_mps": 0.15, "energy_j": e_init, "energy_per_m": 3.0,
                               "deviation_pct": 70.0, "success": False},
                   "final": {"speed_mps": 0.25, "energy_j": e_final, "energy_per_m": 2.0,
                             "deviation_pct": 50.0, "success": False},
                   "episodes": 30, "wall_clock_s": 12.0}
        with open(os.path.join(run_dir, "summary.json"), "w") as f:
            json.dump(summary, f)
        return run_dir, summary, e_init, e_final

    def test_figures_and_table_from_results_folders(self):
        runs = [self.make_run("seed%d" % s, s) for s in range(4)]
        out = os.path.join(self.dir, "out")
        rc, text = run("--results", *[r[0] for r in runs], "--out", out)
        self.assertEqual(rc, 0, text)
        assert_png(self, os.path.join(out, "motion_sequence.png"))
        assert_png(self, os.path.join(out, "training_curves.png"))
        rows = read_metrics(os.path.join(out, "metrics.csv"))
        by = {(r["source"], r["episode"]): r for r in rows}
        # summary.json rows, for every run
        for run_dir, summary, _, _ in runs:
            name = os.path.basename(run_dir)
            for which in ("initial", "final"):
                r = by[(name + "/summary", which)]
                self.assertAlmostEqual(float(r["speed_mps"]), summary[which]["speed_mps"])
                self.assertAlmostEqual(float(r["energy_j"]), summary[which]["energy_j"])
        # recomputed from the first run's trajectories: 8 s at v along x toward (4, 0)
        _, _, e_init, e_final = runs[0]
        for which, v, sway, energy in (("initial", 0.15, 0.02, e_init), ("final", 0.25, 0.01, e_final)):
            r = by[("seed0/trajectory", which)]
            end = np.array([8.0 * v, sway * math.sin(W * 8.0)])
            progress = 4.0 - np.linalg.norm(np.array([4.0, 0.0]) - end)
            self.assertAlmostEqual(float(r["energy_j"]), energy, places=9)
            self.assertAlmostEqual(float(r["speed_mps"]), progress / 8.0, places=9)
            self.assertAlmostEqual(float(r["deviation_pct"]), (4.0 - progress) / 4.0 * 100, places=9)
            self.assertAlmostEqual(float(r["energy_per_m"]), energy / progress, places=9)
        with open(os.path.join(out, "metrics.md")) as f:
            md = f.read()
        self.assertIn("| seed0/trajectory | final |", md)

    def test_nan_in_a_trajectory_is_refused_naming_the_line(self):
        run_dir, _, _, _ = self.make_run("bad", 0)
        path = os.path.join(run_dir, "final", "trajectory.csv")
        with open(path) as f:
            lines = f.readlines()
        lines[5] = lines[5].replace(lines[5].split(",")[1], "nan", 1)
        with open(path, "w") as f:
            f.writelines(lines)
        rc, out = run("--results", run_dir, "--out", os.path.join(self.dir, "out"))
        self.assertEqual(rc, 2, out)
        self.assertIn("trajectory.csv:6", out)

    def test_bad_episodes_header_is_refused(self):
        run_dir, _, _, _ = self.make_run("badhdr", 0)
        with open(os.path.join(run_dir, "episodes.csv"), "w") as f:
            f.write("episode,score\n0,1.0\n")
        rc, out = run("--results", run_dir, "--out", os.path.join(self.dir, "out"))
        self.assertEqual(rc, 2, out)
        self.assertIn("episodes.csv", out)

    def test_robustness_figure_and_table(self):
        rows = []
        for c, ok in (("asc", 0.9), ("es_only", 0.25)):
            for fam, n in (("all", 36), ("nominal", 1), ("current", 16)):
                rows.append({"controller": c, "family": fam, "worlds": n, "success_rate": ok,
                             "deviation_median_pct": 1.5, "deviation_max_pct": 9.0,
                             "energy_per_m_median": 5.5})
        grid = os.path.join(self.dir, "grid_task2.json")
        with open(grid, "w") as f:
            json.dump({"summary": rows, "worlds": []}, f)
        out = os.path.join(self.dir, "rob")
        rc, text = run("--robustness", grid, "--out", out)
        self.assertEqual(rc, 0, text)
        assert_png(self, os.path.join(out, "robustness.png"))
        with open(os.path.join(out, "robustness.md")) as f:
            md = f.read()
        self.assertIn("## grid_task2", md)
        self.assertIn("| asc | current | 16 | 90", md)
        self.assertIn("| es_only | all | 36 | 25", md)
        del rows[3]["success_rate"]
        with open(grid, "w") as f:
            json.dump({"summary": rows}, f)
        rc, text = run("--robustness", grid, "--out", out)
        self.assertEqual(rc, 2, text)
        self.assertIn("summary row 3 lacks success_rate", text)

    def test_nothing_to_analyze_is_refused(self):
        rc, out = run("--out", self.dir)
        self.assertEqual(rc, 2, out)
        self.assertIn("nothing to analyze", out)


def suite():
    load = unittest.TestLoader().loadTestsFromTestCase
    return unittest.TestSuite([load(BodyPoints), load(AnalyzeBag), load(AnalyzeResults)])


if __name__ == "__main__":
    rostest.rosrun("asc_fish", "analyze", "__main__.suite")
