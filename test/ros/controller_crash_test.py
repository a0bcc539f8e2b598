#!/usr/bin/env python3
"""kill -9 of a controller in a running run.launch graph degrades the fish, never stops it.

The test starts `roslaunch asc_fish run.launch` itself (driver:=sim, or driver:=maestro against the
emulated Maestro with a stand-in tracker), records every servo command, kills sac_compensator and
then cpg_global with SIGKILL, and checks, tick by tick: every command finite, inside the joint
limits, never faster than the rated speed over the time since the previous one, and never more than
max_speed / rate (one control period's worth) from the previous one on any joint (also while the
graph shuts down); while the CPG is dead the mux ramps to the safe pose on its own ticks, reaches it
and keeps publishing (no gap in the command stamps longer than GAP_LIMIT); the mux's modes on
/diagnostics (normal -> cpg_only -> normal, normal -> safe_pose -> normal); swimming resumed within
2 s of each respawn.
"""
import math
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time
import unittest
import xmlrpc.client

import rosgraph
import rospy
import rostest
import yaml
from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import Odometry

from asc_fish.msg import JointCommand
from asc_fish.srv import FilePath
from trainer_proc import find_node  # the executables of this package (devel/lib/asc_fish)

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
MUX = yaml.safe_load(open(os.path.join(ROOT, "config", "servo_mux.yaml")))
LIMIT = MUX["upper_limits"][0]
MAX_SPEED = MUX["max_speed"][0]
MAX_DT = MUX["max_dt"]
PERIOD = 1.0 / MUX["rate"]
MAX_STEP = MAX_SPEED * PERIOD  # rad: the most one command may move from the previous one
# Longest silence between commands (in their stamps) while the CPG is dead: its timeout until the
# mux notices, then one own tick a period. The slack of 5 periods (0.1 s) is for a loaded machine,
# where the mux's wall-clock timer can fire late while the simulator's time runs on; without the
# mux's own ticks the silence lasted until the respawned CPG spoke (2.5 s was seen).
GAP_LIMIT = MUX["cpg_timeout"] + 5 * PERIOD
RESUME_WITHIN = 2.0  # s after the respawned node's first message


def node_pid(name):
    master = rosgraph.Master("/controller_crash_test")
    api = master.lookupNode(name)
    return xmlrpc.client.ServerProxy(api).getPid("/controller_crash_test")[2]


class Recorder:
    def __init__(self):
        self.lock = threading.Lock()
        self.servo = []    # (stamp, positions, receipt wall time)
        self.comp = []     # receipt wall time of each compensation
        self.cpg = []      # receipt wall time of each CPG command
        self.modes = []    # (wall time, mode) on each change
        rospy.Subscriber("/fish/servo_command", JointCommand, self.on_servo, queue_size=1000, tcp_nodelay=True)
        rospy.Subscriber("/fish/compensation", JointCommand, lambda m: self.mark(self.comp), queue_size=1000)
        rospy.Subscriber("/fish/cpg_command", JointCommand, lambda m: self.mark(self.cpg), queue_size=1000)
        rospy.Subscriber("/diagnostics", DiagnosticArray, self.on_diag, queue_size=100)

    def mark(self, lst):
        with self.lock:
            lst.append(time.time())

    def on_servo(self, m):
        with self.lock:
            self.servo.append((m.header.stamp.to_sec(), list(m.position), time.time()))

    def on_diag(self, m):
        for st in m.status:
            if st.name.endswith("servo_mux"):
                mode = dict((kv.key, kv.value) for kv in st.values).get("mode")
                with self.lock:
                    if not self.modes or self.modes[-1][1] != mode:
                        self.modes.append((time.time(), mode))

    def mode(self):
        with self.lock:
            return self.modes[-1][1] if self.modes else None

    def first_after(self, lst, t):
        with self.lock:
            return next((x for x in lst if x > t), None)


class ControllerCrash(unittest.TestCase):
    driver = "sim"

    @classmethod
    def setUpClass(cls):
        rospy.init_node("controller_crash_test")
        cls.tmp = tempfile.mkdtemp(prefix="asc_fish_crash_")
        cls.procs = []
        mux = dict(MUX, diagnostics_period=0.05)
        cls.mux_yaml = os.path.join(cls.tmp, "servo_mux.yaml")
        yaml.safe_dump(mux, open(cls.mux_yaml, "w"))
        cls.policy = cls.make_policy()
        args = ["roslaunch", "asc_fish", "run.launch", "driver:=" + cls.driver, "controller:=trained",
                "params_file:=" + os.path.join(ROOT, "config", "cpg_hand_gait.yaml"),
                "policy:=" + cls.policy, "mux_params:=" + cls.mux_yaml, "respawn_delay:=0.5",
                # The hand gait reaches task 1's target after about 21 s: the fish must keep
                # swimming (no route-done stop, docs/run.md) while the controllers are killed.
                "on_done:=continue"]
        if cls.driver == "maestro":
            cls.port = os.path.join(cls.tmp, "maestro")
            cls.board_log = os.path.join(cls.tmp, "board.log")
            cls.procs.append(subprocess.Popen([sys.executable if sys.executable else "/usr/bin/python3",
                                               os.path.join(ROOT, "test", "emulated_maestro.py"),
                                               "--link", cls.port, "--log", cls.board_log, "--log-times"]))
            deadline = time.time() + 10
            while not os.path.exists(cls.port) and time.time() < deadline:
                time.sleep(0.05)
            args.append("port:=" + cls.port)
            # The tracker a real fish would have: a fixed pose, so that the compensator has a state.
            cls.odom_pub = rospy.Publisher("/fish/odom", Odometry, queue_size=10)
            cls.tracker = rospy.Timer(rospy.Duration(0.02), cls.publish_odom)
        cls.rec = Recorder()
        cls.launch_log = open(os.path.join(cls.tmp, "launch.log"), "w")
        cls.launch = subprocess.Popen(args, stdout=cls.launch_log, stderr=subprocess.STDOUT)

    @classmethod
    def publish_odom(cls, _event):
        m = Odometry()
        m.header.stamp = rospy.Time.now()
        m.header.frame_id = "world"
        m.pose.pose.orientation.w = 1.0
        cls.odom_pub.publish(m)

    @classmethod
    def make_policy(cls):
        """An untrained policy saved by sac_compensator itself: its mean action is small but not zero."""
        path = os.path.join(cls.tmp, "policy.bin")
        name = "/policy_maker"
        p = subprocess.Popen([find_node("sac_compensator"), "__name:=policy_maker", "__ns:=/maker"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
        try:
            rospy.wait_for_service("/maker" + name + "/save_policy", timeout=30)
            res = rospy.ServiceProxy("/maker" + name + "/save_policy", FilePath)(path)
            assert res.success, res.message
        finally:
            p.send_signal(signal.SIGINT)
            p.wait(timeout=10)
        return path

    @classmethod
    def tearDownClass(cls):
        if cls.launch.poll() is None:
            cls.launch.send_signal(signal.SIGINT)
            cls.launch.wait(timeout=30)
        for p in cls.procs:
            p.send_signal(signal.SIGINT)
            p.wait(timeout=10)

    def wait_for(self, what, cond, timeout):
        deadline = time.time() + timeout
        while time.time() < deadline:
            if cond():
                return time.time()
            time.sleep(0.01)
        self.fail("%s not within %.1f s (modes so far %s; launch log %s)" % (
            what, timeout, [m for _, m in self.rec.modes], self.launch_log.name))

    def swimming(self):
        """The mux in its normal mode and the last 0.5 s of commands oscillating (tail amplitude)."""
        with self.rec.lock:
            recent = [q for s, q, t in self.rec.servo if t > time.time() - 0.5]
        return self.rec.mode() == "normal" and len(recent) > 5 and \
            max(q[3] for q in recent) - min(q[3] for q in recent) > 0.3

    def kill_and_recover(self, node, degraded_mode, topic_list):
        time.sleep(2.0)  # swim a while first
        pid = node_pid(node)
        t_kill = time.time()
        os.kill(pid, signal.SIGKILL)
        self.wait_for(node + "'s degraded mode " + degraded_mode, lambda: self.rec.mode() == degraded_mode, 5.0)
        self.wait_for(node + " respawned", lambda: self.rec.first_after(topic_list, t_kill + 0.3) is not None, 20.0)
        t_back = self.rec.first_after(topic_list, t_kill + 0.3)
        t_swim = self.wait_for("swimming after " + node + "'s respawn", self.swimming, RESUME_WITHIN + 2.0)
        resumed = t_swim - t_back
        print("%s: killed, %s, back after %.2f s, swimming %.2f s after its first message" % (
            node, degraded_mode, t_back - t_kill, resumed))
        self.assertLessEqual(resumed, RESUME_WITHIN)
        self.assertNotEqual(node_pid(node), pid)
        return t_kill, t_back

    def check_commands(self):
        with self.rec.lock:
            servo = list(self.rec.servo)
        self.assertGreater(len(servo), 100)
        violations = step_violations = 0
        largest_step = 0.0
        for k, (stamp, q, _) in enumerate(servo):
            self.assertEqual(len(q), 4)
            for v in q:
                self.assertTrue(math.isfinite(v), "non-finite servo command %s" % q)
                self.assertLessEqual(abs(v), LIMIT + 1e-9, "servo command %s outside the limits" % q)
            if k:
                dt = stamp - servo[k - 1][0]
                step = max(abs(a - b) for a, b in zip(q, servo[k - 1][1]))
                largest_step = max(largest_step, step)
                if dt >= 0 and step > MAX_SPEED * min(dt, MAX_DT) + 1e-9:
                    violations += 1
                if step > MAX_STEP + 1e-9:
                    step_violations += 1
        print("servo commands: %d, rate-limit violations: %d, largest step %.4f rad (limit %.4f), "
              "steps over the limit: %d" % (len(servo), violations, largest_step, MAX_STEP, step_violations))
        self.assertEqual(violations, 0)
        self.assertEqual(step_violations, 0)

    def check_modes(self):
        """The kills' modes in order (normal -> cpg_only -> normal -> safe_pose -> normal), and no
        safe pose without a CPG silence. A loaded machine can stall the CPG beyond cpg_timeout
        (0.1 s of wall time on the real-fish graph) besides the kill: the mux rightly takes the
        safe pose then, so such a visit is allowed when the CPG's commands really stopped for that
        long (their receipt times, 20 ms of slack for the receipt's own jitter) and the visit was
        reported during that silence or within 0.1 s after it (/diagnostics is sampled every 50 ms
        and the test's subscription may see the CPG's first command before the mux does)."""
        with self.rec.lock:
            modes, cpg = list(self.rec.modes), list(self.rec.cpg)
        expected = ["normal", "cpg_only", "normal", "safe_pose", "normal"]
        k = 0
        for _, m in modes[1:]:  # the first is the start, before the CPG's first command
            if k < len(expected) and m == expected[k]:
                k += 1
        self.assertEqual(k, len(expected), "modes %s lack %s in order" % ([m for _, m in modes], expected))
        self.assertEqual(modes[-1][1], "normal")
        silences = [(a, b) for a, b in zip(cpg, cpg[1:] + [time.time()]) if b - a > MUX["cpg_timeout"] - 0.02]
        for t, m in modes[1:]:
            if m == "safe_pose":
                self.assertTrue(any(a < t <= b + 0.1 for a, b in silences),
                                "safe_pose at %.3f without a CPG silence (silences %s)" % (t, silences))

    def check_cpg_loss(self, t_kill, t_back):
        """Between the kill and the respawned CPG's first command: commands keep coming, the ramp
        reaches the safe pose (config: all zeros) and holds it."""
        with self.rec.lock:
            servo = list(self.rec.servo)
        before = [c for c in servo if c[2] < t_kill]
        dead = [c for c in servo if t_kill <= c[2] < t_back]
        self.assertTrue(before and dead, "no commands around the CPG's death")
        stamps = [before[-1][0]] + [c[0] for c in dead]
        gaps = [b - a for a, b in zip(stamps, stamps[1:])]
        safe = [c for c in dead if max(abs(v) for v in c[1]) < 1e-9]
        print("CPG dead %.2f s: %d commands, longest gap %.3f s (limit %.3f), at the safe pose from command %d" % (
            t_back - t_kill, len(dead), max(gaps), GAP_LIMIT, len(dead) - len(safe)))
        self.assertLessEqual(max(gaps), GAP_LIMIT)
        self.assertTrue(safe, "the safe pose was never reached while the CPG was dead")
        self.assertLess(max(abs(v) for v in dead[-1][1]), 1e-9, "the safe pose was not held")

    def test_kill_controllers(self):
        self.wait_for("swimming at the start", self.swimming, 60.0)
        self.kill_and_recover("/sac_compensator", "cpg_only", self.rec.comp)
        t_kill, t_back = self.kill_and_recover("/cpg_global", "safe_pose", self.rec.cpg)
        self.check_cpg_loss(t_kill, t_back)
        modes = [m for _, m in self.rec.modes]
        print("mode sequence:", modes)
        self.check_modes()
        # The graph shuts down as on Ctrl-C: its last commands respect the rate limit too.
        self.launch.send_signal(signal.SIGINT)
        self.launch.wait(timeout=30)
        time.sleep(0.5)
        self.check_commands()
        if self.driver == "maestro":
            self.check_board()

    def check_board(self):
        """What the emulated board received: every target within limits and rated speed, timed."""
        cal = yaml.safe_load(open(os.path.join(ROOT, "config", "maestro.yaml")))
        centre = cal.get("centre_us", [1500.0] * 4)
        per_rad = cal.get("us_per_rad", [636.62] * 4)
        last = {}
        targets = violations = reconnects = 0
        parked = set()
        log = []
        for line in open(self.board_log):
            if not line.startswith("#"):
                t, hexbytes = line.split(" ", 1)
                log.append((t, bytes.fromhex(hexbytes.strip())))
        for i, (t, b) in enumerate(log):
            if b[0] == 0x87 and targets:
                # Set Speed after driving began. The driver's connect() sends one per channel, each
                # followed by Set Acceleration: a reconnect (a reply later than reply_timeout on a
                # loaded machine closes the port, and the driver reopens it). Otherwise it is the
                # parking on shutdown, with the board's own rate limit on, so the board ramps to the
                # safe pose by itself.
                following = log[i + 1][1] if i + 1 < len(log) else b""
                if following[:2] == bytes([0x89, b[1]]):
                    reconnects += b[1] == 0
                    continue
                self.assertGreater(b[2] | (b[3] << 7), 0, "parked without a board speed limit")
                parked.add(b[1])
                continue
            if b[0] != 0x84:
                continue
            ch, us = b[1], (b[2] | (b[3] << 7)) / 4.0
            if ch > 3 or us == 0:
                continue
            targets += 1
            q = (us - centre[ch]) / per_rad[ch]
            self.assertLessEqual(abs(q), LIMIT + 1e-3)
            if ch in parked:
                self.assertAlmostEqual(q, 0.0, delta=1e-3, msg="parked away from the safe pose")
            elif ch in last:
                dt = float(t) - last[ch][0]
                # A tick's step is bounded by the rated speed over the time since the previous tick
                # (arrival times jitter, hence the margin; a jump to the safe pose is 0.3 rad or more).
                if abs(q - last[ch][1]) > MAX_SPEED * max(dt, 0.0) * 1.5 + 0.02:
                    violations += 1
            last[ch] = (float(t), q)
        self.assertEqual(parked, {0, 1, 2, 3}, "the driver did not park every servo on shutdown")
        print("board targets: %d, violations: %d, reconnects: %d" % (targets, violations, reconnects))
        self.assertGreater(targets, 100)
        self.assertEqual(violations, 0)


class ControllerCrashMaestro(ControllerCrash):
    driver = "maestro"


if __name__ == "__main__":
    cls = ControllerCrashMaestro if "--maestro" in sys.argv else ControllerCrash
    rostest.rosrun("asc_fish", "controller_crash_" + cls.driver, cls, [a for a in sys.argv if a != "--maestro"])
