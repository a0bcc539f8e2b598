<launch>
  <!-- servo_driver alone: fish/servo_command -> a Pololu Maestro on `port` -> fish/joint_states. -->
  <arg name="port" default="/dev/ttyACM0"/>
  <arg name="config" default="$(find asc_fish)/config/maestro.yaml"/>
  <!-- Refuses an argument this file does not declare (roslaunch would ignore it) while roslaunch
       reads this file, before any node starts: launch_check ($(find) followed by a name resolves
       to the package's executable, as xacro's command does). -->
  <param name="launch_check/servo_driver" command="$(find asc_fish)/launch_check --launch-file $(dirname)/servo_driver.launch"/>
  <node pkg="asc_fish" type="servo_driver" name="servo_driver" output="screen" respawn="true">
    <rosparam command="load" file="$(arg config)"/>
    <param name="port" value="$(arg port)"/>
  </node>
</launch>
