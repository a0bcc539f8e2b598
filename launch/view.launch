<launch>
  <!-- The simulated fish with its RViz markers. rviz:=false when there is no display (here). -->
  <arg name="sim" default="true" doc="start the simulator (false: view a running graph or a bag)"/>
  <arg name="rviz" default="false" doc="start rviz with rviz/fish.rviz (needs a display)"/>
  <arg name="mode" default="paced"/>
  <arg name="real_time_factor" default="1.0"/>
  <arg name="reach_radius" default="0.1" doc="m, the disc drawn around the target (config/task1.yaml reach_radius)"/>
  <arg name="trail_length" default="2000" doc="odometry points kept for the nose's path"/>

  <!-- Refuses an argument this file does not declare (roslaunch would ignore it) while roslaunch
       reads this file, before any node starts: launch_check ($(find) followed by a name resolves
       to the package's executable, as xacro's command does). -->
  <param name="launch_check/view" command="$(find asc_fish)/launch_check --launch-file $(dirname)/view.launch"/>

  <include if="$(arg sim)" file="$(find asc_fish)/launch/sim.launch">
    <arg name="mode" value="$(arg mode)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
  </include>
  <node pkg="asc_fish" type="fish_markers" name="fish_markers" output="screen" required="true">
    <param name="reach_radius" value="$(arg reach_radius)"/>
    <param name="trail_length" value="$(arg trail_length)"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find asc_fish)/rviz/fish.rviz"/>
</launch>
