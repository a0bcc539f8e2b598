<launch>
  <!-- The local compensation module. Override any parameter of config/sac.yaml with args or rosparam. -->
  <arg name="config" default="$(find asc_fish)/config/sac.yaml"/>
  <arg name="policy_file" default=""/>
  <arg name="algorithm" default="sac"/>
  <node pkg="asc_fish" type="sac_compensator" name="sac_compensator" output="screen" required="true">
    <rosparam command="load" file="$(arg config)"/>
    <param name="policy_file" value="$(arg policy_file)"/>
    <param name="algorithm" value="$(arg algorithm)"/>
  </node>
</launch>
