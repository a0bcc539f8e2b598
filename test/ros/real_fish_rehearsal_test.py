#!/usr/bin/env python3
"""The operator's side of a real-fish training (test/ros/real_fish_rehearsal.test).

Before each episode the trainer holds the fish at the safe pose (fish/estop) and asks for
~next_episode. The test plays the operator: it puts the "tank" fish back at the start with the tank
simulator's reset and calls next_episode; once it calls without putting the fish back, and the
trainer must refuse to score that start and ask again. Training must end with every planned
episode scored and the results written.
"""
import json
import math
import os
import threading
import time
import unittest

import rospy
import rostest
from asc_fish.msg import TrainerStatus
from asc_fish.srv import ResetSim
from nav_msgs.msg import Odometry
from std_msgs.msg import Bool
from std_srvs.srv import Trigger


class RealFishRehearsal(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.holds = []      # fish/estop values in order
        self.pose = None
        self.status = None
        rospy.Subscriber("/fish/estop", Bool, self.on_estop, queue_size=100)
        rospy.Subscriber("/fish/odom", Odometry, self.on_odom, queue_size=10)
        rospy.Subscriber("/trainer/status", TrainerStatus, self.on_status, queue_size=100)

    def on_estop(self, m):
        with self.lock:
            self.holds.append(m.data)

    def on_odom(self, m):
        with self.lock:
            self.pose = (m.pose.pose.position.x, m.pose.pose.position.y)

    def on_status(self, m):
        with self.lock:
            self.status = m

    def test_operator_protocol(self):
        rospy.wait_for_service("/trainer/next_episode", 60)
        rospy.wait_for_service("/tank/mujoco_fish_sim/reset", 60)
        next_episode = rospy.ServiceProxy("/trainer/next_episode", Trigger)
        reset = rospy.ServiceProxy("/tank/mujoco_fish_sim/reset", ResetSim)
        prompts = refused = 0
        forgot_once = False
        deadline = time.time() + 360
        while time.time() < deadline:
            with self.lock:
                st = self.status
            if st is not None and st.state == "done":
                break
            if st is None or st.state != "waiting_for_operator":
                time.sleep(0.05)
                continue
            # The trainer holds the fish and waits: be the operator.
            t0 = time.time()
            while time.time() - t0 < 2.0:  # fish/estop and trainer/status come on two connections
                with self.lock:
                    held = bool(self.holds) and self.holds[-1]
                if held:
                    break
                time.sleep(0.02)
            self.assertTrue(held, "the trainer waits for the operator without holding the fish")
            self.assertIn("/trainer/next_episode", st.message)  # what the operator is asked to do
            prompts += 1
            with self.lock:
                pose = self.pose
            leave = prompts >= 3 and not forgot_once and pose is not None and math.hypot(*pose) > 0.1
            if leave:
                forgot_once = True  # the fish is where the last episode left it: this start must be refused
            else:
                self.assertTrue(reset(0.0, 0.0, 0.0).success)
                # As an operator watching the tracker: it has lost the fish (a jump of the whole
                # episode's length) and takes its timeout to find it again at the start.
                t0 = time.time()
                while time.time() - t0 < 10:
                    with self.lock:
                        back = self.pose is not None and math.hypot(*self.pose) < 0.05
                    if back:
                        break
                    time.sleep(0.02)
                time.sleep(0.1)
            res = next_episode()
            self.assertTrue(res.success, res.message)
            # Wait until the trainer has taken it (its status leaves waiting_for_operator).
            t0 = time.time()
            while time.time() - t0 < 10:
                with self.lock:
                    if self.status.state != "waiting_for_operator":
                        break
                time.sleep(0.02)
            if leave:
                # Refused: within a tick or two the trainer waits again, the fish held.
                t0 = time.time()
                while time.time() - t0 < 10:
                    with self.lock:
                        if self.status.state == "waiting_for_operator":
                            refused += 1
                            break
                    time.sleep(0.02)
        with self.lock:
            st = self.status
        self.assertIsNotNone(st)
        self.assertEqual(st.state, "done", "training did not finish: %s" % st)
        self.assertTrue(forgot_once, "the test never got to leave the fish away from the start")
        self.assertEqual(refused, 1, "the trainer scored an episode that started away from the start")
        results = rospy.get_param("/trainer/results_dir")
        summary = json.load(open(os.path.join(results, "summary.json")))
        print("rehearsal: %d operator prompts, %d refused start, %s episodes, final %s" % (
            prompts, refused, summary.get("episodes"), summary.get("final")))
        self.assertGreaterEqual(summary["episodes"], 7)
        self.assertGreaterEqual(prompts, summary["episodes"] + refused, "one prompt per episode and per refusal")


if __name__ == "__main__":
    rospy.init_node("real_fish_rehearsal_test")
    rostest.rosrun("asc_fish", "real_fish_rehearsal", RealFishRehearsal)
