<launch>
  <!-- The local compensation module. Override any parameter of config/sac.yaml with args or rosparam. -->
  <arg name="config" default="$(find asc_fish)/config/sac.yaml"/>
  <arg name="policy_file" default=""/>
  <arg name="algorithm" default="sac"/>
  <!-- Refuses an argument this file does not declare (roslaunch would ignore it) while roslaunch
       reads this file, before any node starts: launch_check ($(find) followed by a name resolves
       to the package's executable, as xacro's command does). -->
  <param name="launch_check/sac_compensator" command="$(find asc_fish)/launch_check --launch-file $(dirname)/sac_compensator.launch"/>
  <node pkg="asc_fish" type="sac_compensator" name="sac_compensator" output="screen" required="true">
    <rosparam command="load" file="$(arg config)"/>
    <param name="policy_file" value="$(arg policy_file)"/>
    <param name="algorithm" value="$(arg algorithm)"/>
  </node>
</launch>
