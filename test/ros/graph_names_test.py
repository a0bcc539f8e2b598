#!/usr/bin/env python3
"""No node names a topic, service or parameter of the graph absolutely.

Every node resolves its names in its namespace, so that `roslaunch ... ns:=fish2` (two_fish) gives a
second fish a graph of its own. One absolute name ("/fish/odom") in a node would join the second fish
to the first one's topic, and nothing but a namespaced run would show it. This test reads the nodes'
C++ (src/ros, src/nodes, include/asc_fish/ros) for string literals that start with a slash.

Absolute on purpose: /diagnostics, /clock and /use_sim_time (ROS conventions, one per graph); device
and file paths (/dev/..., a literal with a dot: a file name joined to a folder); and bag_recording's
topic names, which are names inside bags, not in the graph (readBagRecording finds either spelling).
"""
import glob
import os
import re
import sys
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", ".."))
SCANNED = ["src/ros/*.cpp", "src/nodes/*.cpp", "include/asc_fish/ros/*.h"]
NOT_GRAPH_FILES = {"bag_recording.cpp", "bag_recording.h"}
CONVENTIONS = {"/diagnostics", "/clock", "/use_sim_time"}
LITERAL_RE = re.compile(r'"(/[A-Za-z_~][^"\s]*)"')


def absolute_names(text):
    """(line, name) of every absolute graph name in C++ text; comments are not code."""
    found = []
    for number, line in enumerate(text.splitlines(), 1):
        code = line.split("//", 1)[0]
        for m in LITERAL_RE.finditer(code):
            name = m.group(1)
            if name in CONVENTIONS or name.startswith("/dev/") or "." in name:
                continue
            found.append((number, name))
    return found


class GraphNamesTest(unittest.TestCase):
    def test_the_check_finds_an_absolute_name(self):
        # The scanner itself: it must see what it is looking for, and pass what is allowed.
        code = ('pub_ = nh.advertise<nav_msgs::Odometry>("/fish/odom", 10);\n'
                'sub_ = nh.subscribe("fish/target", 1, &Node::onTarget, this);\n'
                'diag_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);\n'
                'const std::string port = "/dev/ttyACM0";  // "/not/code" in a comment\n'
                'dir + "/segments.yaml";\n'
                'ros::service::call("/sac_compensator/save_learner", srv);\n')
        self.assertEqual(absolute_names(code), [(1, "/fish/odom"), (6, "/sac_compensator/save_learner")])

    def test_no_node_names_the_graph_absolutely(self):
        files = sorted(f for pattern in SCANNED for f in glob.glob(os.path.join(ROOT, pattern))
                       if os.path.basename(f) not in NOT_GRAPH_FILES)
        self.assertGreater(len(files), 20, "the nodes' sources were not found under " + ROOT)
        bad = []
        for path in files:
            with open(path) as f:
                for number, name in absolute_names(f.read()):
                    bad.append("%s:%d: \"%s\"" % (os.path.relpath(path, ROOT), number, name))
        self.assertEqual(bad, [], "absolute graph names (a namespaced fish would share them; name them "
                         "relative, or add a convention to this test with its reason):\n" + "\n".join(bad))


if __name__ == "__main__":
    import rostest
    rostest.rosrun("asc_fish", "graph_names", GraphNamesTest, sys.argv)
