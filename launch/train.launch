<launch>
  <!-- ASC training of one task with the whole graph running (docs/trainer.md):
         roslaunch asc_fish train.launch task:=task1 seed:=1 [backend:=graph] [record:=false]
       The simulator runs in lockstep on sim time; cpg_global answers each joint state and servo_mux
       each CPG command (waiting for the compensation of the same tick), so an episode through the
       graph is deterministic. The trainer is required: the launch ends when training ends. -->
  <arg name="task" default="task1" doc="task1 | task2 | task_waypoints: config/TASK.yaml"/>
  <arg name="seed" default="1"/>
  <arg name="backend" default="inproc" doc="inproc | graph"/>
  <arg name="record" default="true" doc="rosbag of the graph's topics (launch/record.launch)"/>
  <arg name="results_dir" default="$(env HOME)/.ros/asc_fish_results/$(arg task)_seed$(arg seed)"/>
  <arg name="init" default="hand" doc="hand | random | a CPG parameter file"/>
  <arg name="train_config" default="$(find asc_fish)/config/train.yaml"/>
  <arg name="threads" default="2"/>
  <arg name="demo" default="true" doc="inproc: a demonstration episode through the graph after each phase"/>
  <arg name="bag_dir" default="$(arg results_dir)"/>

  <!-- A misspelt backend or task is refused by roslaunch. -->
  <arg name="backend_is_known" value="$(eval {'inproc': True, 'graph': True}[backend])"/>
  <arg name="task_is_known" value="$(eval {'task1': True, 'task2': True, 'task_waypoints': True}[task])"/>

  <param name="/use_sim_time" value="true"/>
  <node pkg="asc_fish" type="mujoco_fish_sim" name="mujoco_fish_sim" output="screen" required="true">
    <rosparam command="load" file="$(find asc_fish)/config/sim.yaml"/>
    <param name="mode" value="lockstep"/>
  </node>
  <node pkg="asc_fish" type="cpg_global" name="cpg_global" output="screen" required="true">
    <rosparam command="load" file="$(find asc_fish)/config/cpg_global.yaml"/>
    <param name="params_file" value="$(find asc_fish)/config/cpg_hand_gait.yaml"/>
    <param name="trigger" value="state"/>
  </node>
  <node pkg="asc_fish" type="sac_compensator" name="sac_compensator" output="screen" required="true">
    <rosparam command="load" file="$(find asc_fish)/config/sac.yaml"/>
  </node>
  <node pkg="asc_fish" type="servo_mux" name="servo_mux" output="screen" required="true">
    <rosparam command="load" file="$(find asc_fish)/config/servo_mux.yaml"/>
    <param name="trigger" value="cpg"/>
    <param name="wait_for_compensation" value="true"/>
    <!-- Sim time stands still while the mux waits: be generous in lockstep. -->
    <param name="compensation_wait" value="0.5"/>
    <param name="restart_on_clock_jump" value="true"/>
  </node>

  <node pkg="asc_fish" type="trainer" name="trainer" output="screen" required="true">
    <param name="task" value="$(find asc_fish)/config/$(arg task).yaml"/>
    <param name="train_config" value="$(arg train_config)"/>
    <param name="init" value="$(arg init)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="threads" value="$(arg threads)"/>
    <param name="results_dir" value="$(arg results_dir)"/>
    <param name="backend" value="$(arg backend)"/>
    <param name="demo" value="$(arg demo)"/>
  </node>

  <include if="$(arg record)" file="$(find asc_fish)/launch/record.launch">
    <arg name="task" value="$(arg task)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="dir" value="$(arg bag_dir)"/>
  </include>
</launch>
