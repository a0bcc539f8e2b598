<launch>
  <!-- servo_mux alone: fish/cpg_command + fish/compensation -> fish/servo_command. -->
  <arg name="config" default="$(find asc_fish)/config/servo_mux.yaml"/>
  <arg name="restart_on_clock_jump" default="false"/>
  <arg name="compensation_limit" default="" doc="rad: the largest compensation the mux passes; empty: the config's"/>
  <!-- Refuses an argument this file does not declare (roslaunch would ignore it) while roslaunch
       reads this file, before any node starts: launch_check. -->
  <param name="launch_check/servo_mux" command="$(find asc_fish)/launch_check --launch-file $(dirname)/servo_mux.launch"/>
  <node pkg="asc_fish" type="servo_mux" name="servo_mux" output="screen" required="true">
    <rosparam command="load" file="$(arg config)"/>
    <param name="restart_on_clock_jump" value="$(arg restart_on_clock_jump)"/>
    <param if="$(eval compensation_limit != '')" name="compensation_limit" type="double" value="$(arg compensation_limit)"/>
  </node>
</launch>
