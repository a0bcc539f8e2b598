<launch>
  <!-- The simulated fish. mode:=lockstep makes it the clock and waits for each tick's command. -->
  <arg name="mode" default="paced"/>
  <arg name="real_time_factor" default="1.0"/>
  <arg name="use_sim_time" default="$(eval arg('mode') == 'lockstep')"/>
  <arg name="model" default="$(find asc_fish)/models/fish.xml"/>
  <arg name="config" default="$(find asc_fish)/config/sim.yaml"/>
  <arg name="frame_prefix" default="fish/" doc="tf frames PREFIXhead, PREFIXlink1..4 (one prefix per fish)"/>

  <!-- Refuses an argument this file does not declare (roslaunch would ignore it) while roslaunch
       reads this file, before any node starts: launch_check ($(find) followed by a name resolves
       to the package's executable, as xacro's command does). -->
  <param name="launch_check/sim" command="$(find asc_fish)/launch_check --launch-file $(dirname)/sim.launch"/>
  <param name="/use_sim_time" value="$(arg use_sim_time)"/>
  <node pkg="asc_fish" type="mujoco_fish_sim" name="mujoco_fish_sim" output="screen" required="true">
    <rosparam command="load" file="$(arg config)"/>
    <param name="model_path" value="$(arg model)"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="frame_prefix" value="$(arg frame_prefix)"/>
  </node>
</launch>
