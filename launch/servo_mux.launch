<launch>
  <!-- servo_mux alone: fish/cpg_command + fish/compensation -> fish/servo_command. -->
  <arg name="config" default="$(find asc_fish)/config/servo_mux.yaml"/>
  <arg name="restart_on_clock_jump" default="false"/>
  <node pkg="asc_fish" type="servo_mux" name="servo_mux" output="screen" required="true">
    <rosparam command="load" file="$(arg config)"/>
    <param name="restart_on_clock_jump" value="$(arg restart_on_clock_jump)"/>
  </node>
</launch>
