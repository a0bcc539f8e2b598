<?xml version="1.0"?>
<package format="3">
  <name>asc_fish</name>
  <version>0.1.0</version>
  <description>
    Adversarial Structured Control for a 5-link robotic fish: a Hopf CPG optimised by an
    Evolution Strategy plus a Soft Actor-Critic compensator, simulated in MuJoCo and
    deployable on a real fish through a Pololu Maestro servo controller.
  </description>
  <maintainer email="asc_fish@example.org">asc_fish developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>rosbag</depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <depend>boost</depend>
  <depend>nlopt</depend>
  <!-- ES over MPI (train_asc under mpirun): Debian's libopenmpi-dev and openmpi-bin. -->
  <depend>openmpi</depend>
  <!-- MuJoCo 2.2 comes from Debian's libmujoco-dev (no rosdep key). -->

  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <exec_depend>rostopic</exec_depend>
  <exec_depend>rosbash</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numpy</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>gtest</test_depend>
</package>
