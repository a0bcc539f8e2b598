<launch>
  <!-- The global module: a Hopf CPG publishing /fish/cpg_command. -->
  <arg name="params_file" default="$(find asc_fish)/config/cpg_hand_gait.yaml"/>
  <arg name="trigger" default="state"/>
  <arg name="control_rate" default="50.0"/>
  <!-- Refuses an argument this file does not declare (roslaunch would ignore it) while roslaunch
       reads this file, before any node starts: launch_check ($(find) followed by a name resolves
       to the package's executable, as xacro's command does). -->
  <param name="launch_check/cpg_global" command="$(find asc_fish)/launch_check --launch-file $(dirname)/cpg_global.launch"/>
  <node pkg="asc_fish" type="cpg_global" name="cpg_global" output="screen" required="true">
    <rosparam command="load" file="$(find asc_fish)/config/cpg_global.yaml"/>
    <param name="params_file" value="$(arg params_file)"/>
    <param name="trigger" value="$(arg trigger)"/>
    <param name="control_rate" value="$(arg control_rate)"/>
  </node>
</launch>
