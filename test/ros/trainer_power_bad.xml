<launch>
  <!-- Included by trainer_power_stops.test and trainer_power_nan.test: the graph with no meter of
       its own; the test publishes fish/power_meter itself, stamped by /clock, and spoils it (~mode). -->
  <arg name="mode"/>
  <param name="/use_sim_time" value="true"/>
  <node pkg="asc_fish" type="mujoco_fish_sim" name="mujoco_fish_sim" required="true">
    <rosparam command="load" file="$(find asc_fish)/config/sim.yaml"/>
    <param name="mode" value="lockstep"/>
  </node>
  <node pkg="asc_fish" type="cpg_global" name="cpg_global" required="true">
    <rosparam command="load" file="$(find asc_fish)/config/cpg_global.yaml"/>
    <param name="params_file" value="$(find asc_fish)/config/cpg_hand_gait.yaml"/>
  </node>
  <node pkg="asc_fish" type="sac_compensator" name="sac_compensator" required="true">
    <rosparam command="load" file="$(find asc_fish)/config/sac.yaml"/>
    <param name="power_meter" value="true"/>
  </node>
  <node pkg="asc_fish" type="servo_mux" name="servo_mux" required="true">
    <rosparam command="load" file="$(find asc_fish)/config/servo_mux.yaml"/>
    <param name="compensation_wait" value="1.0"/>
    <param name="restart_on_clock_jump" value="true"/>
  </node>
  <node pkg="asc_fish" type="trainer" name="trainer" output="screen">
    <param name="task" value="$(find asc_fish)/test/ros/trainer_task.yaml"/>
    <param name="train_config" value="$(find asc_fish)/test/ros/trainer_tiny.yaml"/>
    <param name="results_dir" value="/tmp/$(anon trainer_power_bad_test)"/>
    <param name="shutdown_when_done" value="false"/>
    <param name="autostart" value="false"/>
    <param name="episode_timeout" value="120.0"/>
    <param name="backend" value="graph"/>
    <param name="energy_source" value="power"/>
  </node>
  <test test-name="trainer_power_$(arg mode)" pkg="asc_fish" type="trainer_power_bad_test.py" time-limit="240.0">
    <param name="mode" value="$(arg mode)"/>
  </test>
</launch>
