<launch>
  <!-- The controller graph (cpg_global, sac_compensator, servo_mux) on either the simulator or the
       real fish, with the same topics:
         roslaunch asc_fish run.launch driver:=sim task:=task1
         roslaunch asc_fish run.launch driver:=maestro port:=/dev/ttyACM0 task:=task2 -->
  <arg name="driver" default="sim"/>           <!-- sim | maestro -->
  <arg name="port" default="/dev/ttyACM0"/>    <!-- maestro only -->
  <arg name="task" default="task1"/>           <!-- task1: (4, 0); task2: (2.5, 2.5) -->
  <arg name="target_x" default="$(eval {'task1': 4.0, 'task2': 2.5}[task])"/>
  <arg name="target_y" default="$(eval {'task1': 0.0, 'task2': 2.5}[task])"/>
  <arg name="cpg_params" default="$(find asc_fish)/config/cpg_global.yaml"/>
  <arg name="sac_params" default="$(find asc_fish)/config/sac.yaml"/>
  <arg name="mux_params" default="$(find asc_fish)/config/servo_mux.yaml"/>
  <arg name="maestro_params" default="$(find asc_fish)/config/maestro.yaml"/>
  <arg name="policy" default=""/>              <!-- a saved compensator policy to load, if any -->

  <!-- Refuse a misspelt driver instead of silently starting neither. -->
  <arg name="driver_is_known" value="$(eval {'sim': True, 'maestro': True}[driver])"/>

  <!-- In simulation the mux runs on sim time and follows resets; on the fish, wall time. -->
  <param name="/use_sim_time" value="$(eval driver == 'sim')"/>

  <group if="$(eval driver == 'sim')">
    <!-- sim.launch starts mujoco_fish_sim with config/sim.yaml (lockstep there). -->
    <include file="$(find asc_fish)/launch/sim.launch"/>
  </group>
  <group if="$(eval driver == 'maestro')">
    <include file="$(find asc_fish)/launch/servo_driver.launch">
      <arg name="port" value="$(arg port)"/>
      <arg name="config" value="$(arg maestro_params)"/>
    </include>
  </group>

  <node pkg="asc_fish" type="cpg_global" name="cpg_global" output="screen">
    <rosparam command="load" file="$(arg cpg_params)"/>
  </node>
  <node pkg="asc_fish" type="sac_compensator" name="sac_compensator" output="screen">
    <rosparam command="load" file="$(arg sac_params)"/>
    <param name="policy_file" value="$(arg policy)" if="$(eval policy != '')"/>
  </node>
  <include file="$(find asc_fish)/launch/servo_mux.launch">
    <arg name="config" value="$(arg mux_params)"/>
    <arg name="restart_on_clock_jump" value="$(eval driver == 'sim')"/>
  </include>

  <!-- The goal, latched, in the world frame. -->
  <node pkg="rostopic" type="rostopic" name="target_publisher"
        args="pub -l /fish/target geometry_msgs/PointStamped
              '{header: {frame_id: world}, point: {x: $(arg target_x), y: $(arg target_y), z: 0.0}}'"/>
</launch>
