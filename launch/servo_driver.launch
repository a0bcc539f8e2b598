<launch>
  <!-- servo_driver alone: fish/servo_command -> a Pololu Maestro on `port` -> fish/joint_states. -->
  <arg name="port" default="/dev/ttyACM0"/>
  <arg name="config" default="$(find asc_fish)/config/maestro.yaml"/>
  <node pkg="asc_fish" type="servo_driver" name="servo_driver" output="screen" respawn="true">
    <rosparam command="load" file="$(arg config)"/>
    <param name="port" value="$(arg port)"/>
  </node>
</launch>
