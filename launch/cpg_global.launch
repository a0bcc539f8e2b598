<launch>
  <!-- The global module: a Hopf CPG publishing /fish/cpg_command. -->
  <arg name="params_file" default="$(find asc_fish)/config/cpg_hand_gait.yaml"/>
  <arg name="trigger" default="state"/>
  <arg name="control_rate" default="50.0"/>
  <node pkg="asc_fish" type="cpg_global" name="cpg_global" output="screen" required="true">
    <rosparam command="load" file="$(find asc_fish)/config/cpg_global.yaml"/>
    <param name="params_file" value="$(arg params_file)"/>
    <param name="trigger" value="$(arg trigger)"/>
    <param name="control_rate" value="$(arg control_rate)"/>
  </node>
</launch>
