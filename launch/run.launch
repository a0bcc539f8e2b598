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
  <!-- The controller: "trained" loads cpg_params.yaml and policy.bin from a training run's results
       folder (train.launch's default folder for this task and seed 1); "hand" runs the hand gait
       with no compensator. A missing file stops the node that needs it, naming the file. -->
  <arg name="controller" default="trained"/>    <!-- trained | hand -->
  <arg name="results_dir" default="$(env HOME)/.ros/asc_fish_results/$(arg task)_seed1"/>
  <arg name="params_file" default="$(eval results_dir + '/cpg_params.yaml' if controller == 'trained' else find('asc_fish') + '/config/cpg_hand_gait.yaml')"/>
  <arg name="policy" default="$(eval results_dir + '/policy.bin' if controller == 'trained' else '')"/>

  <!-- Refuse a misspelt driver instead of silently starting neither. -->
  <arg name="driver_is_known" value="$(eval {'sim': True, 'maestro': True}[driver])"/>

  <!-- In simulation the mux runs on sim time and follows resets; on the fish, wall time. -->
  <param name="/use_sim_time" value="$(eval driver == 'sim')"/>

  <group if="$(eval driver == 'sim')">
    <!-- The simulator in real time, on sim time (it is the clock). -->
    <include file="$(find asc_fish)/launch/sim.launch">
      <arg name="mode" value="paced"/>
      <arg name="use_sim_time" value="true"/>
    </include>
  </group>
  <group if="$(eval driver == 'maestro')">
    <include file="$(find asc_fish)/launch/servo_driver.launch">
      <arg name="port" value="$(arg port)"/>
      <arg name="config" value="$(arg maestro_params)"/>
    </include>
  </group>

  <arg name="controller_is_known" value="$(eval {'trained': True, 'hand': True}[controller])"/>
  <node pkg="asc_fish" type="cpg_global" name="cpg_global" output="screen" required="true">
    <rosparam command="load" file="$(arg cpg_params)"/>
    <param name="params_file" value="$(arg params_file)"/>
  </node>
  <node pkg="asc_fish" type="sac_compensator" name="sac_compensator" output="screen" required="true">
    <rosparam command="load" file="$(arg sac_params)"/>
    <param name="policy_file" value="$(arg policy)" if="$(eval policy != '')"/>
    <!-- The hand gait runs open loop: the compensator outputs zero. -->
    <param name="active" value="$(eval controller != 'hand')"/>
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
