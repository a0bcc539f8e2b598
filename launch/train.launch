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

  <!-- The graph of one deterministic episode at a time (docs/graph.md): lockstep sim, cpg_global,
       sac_compensator and servo_mux. The trainer publishes /fish/target itself. -->
  <include file="$(find asc_fish)/launch/graph_episode.launch">
    <arg name="task" value="none"/>
  </include>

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
