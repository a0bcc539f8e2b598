<launch>
  <!-- ASC training of one task with the whole graph running (docs/trainer.md):
         roslaunch asc_fish train.launch task:=task1 seed:=1 [backend:=graph] [record:=false]
       The simulator runs in lockstep on sim time; cpg_global answers each joint state and servo_mux
       each CPG command (waiting for the compensation of the same tick), so an episode through the
       graph is deterministic. The trainer is required: the launch ends when training ends. -->
  <arg name="task" default="task1" doc="task1 | task2 | task_waypoints: config/TASK.yaml; family: the controller family (train_family)"/>
  <arg name="family" default="$(find asc_fish)/config/family.yaml" doc="task:=family only: the family spec"/>
  <arg name="seed" default="1"/>
  <arg name="backend" default="inproc" doc="inproc | graph"/>
  <arg name="record" default="true" doc="rosbag of the graph's topics (launch/record.launch)"/>
  <arg name="results_dir" default="$(env HOME)/.ros/asc_fish_results/$(arg task)_seed$(arg seed)"/>
  <arg name="init" default="hand" doc="hand | random | random:N | a CPG parameter file | a finished training's results folder (fine-tune: docs/training.md)"/>
  <!-- Empty: the task file's train_config (config/task1.yaml: config/train_track_prior.yaml, task2:
       config/train_track_k01_prior.yaml; a task without one config/train.yaml), with either backend:
       the graph's sac_compensator learns with the learner the trainer builds from it (docs/trainer.md). -->
  <arg name="train_config" default=""
       doc="the training schedule; empty: the task's train_config (task1: config/train_track_prior.yaml, task2: config/train_track_k01_prior.yaml), else config/train.yaml"/>
  <arg name="threads" default="2"/>
  <arg name="demo" default="true" doc="inproc: a demonstration episode through the graph after each phase"/>
  <arg name="bag_dir" default="$(arg results_dir)"/>
  <arg name="model" default="$(find asc_fish)/models/fish.xml" doc="the MuJoCo model trained on (e.g. one fit_model wrote): the in-process rollouts and the simulator"/>
  <arg name="randomisation" default="" doc="train in randomised worlds drawn from this file (a path such as the package config/randomisation.yaml; docs/robustness.md), with either backend (graph: the trainer sets each episode's world on the simulator and the compensator); empty: the train config (nominal)"/>
  <arg name="driver" default="sim" doc="sim | maestro: train the real fish (backend:=graph; pose from a tracker on fish/odom)"/>
  <arg name="port" default="/dev/ttyACM0" doc="maestro only: the board's command port"/>
  <arg name="maestro_params" default="$(find asc_fish)/config/maestro.yaml"/>
  <arg name="energy_source" default="$(eval 'measured' if arg('driver') == 'sim' else 'power')"
       doc="measured: the simulator's fish/energy; efforts: |tau dq| from fish/joint_states (a driver that reports efforts; the Maestro reports none); power: the servo rail's meter on fish/power_meter (docs/power_meter.md)"/>
  <arg name="power_meter_rate" default="$(eval 100 if arg('energy_source') == 'power' and arg('driver') == 'sim' else 0)"
       doc="driver:=sim: the simulator's emulated meter on fish/power_meter, Hz (a whole multiple of 50; 0: none)"/>
  <arg name="start_tolerance" default="0.3" doc="m, maestro only: an episode whose tracked start is farther from the task's start is not scored (the task is framed from the start it had; a swim back accepts 2 cm less)"/>
  <arg name="reset" default="$(eval 'swim_back' if arg('driver') == 'maestro' else 'operator')"
       doc="maestro only: swim_back (the trainer swims the fish back to the start between episodes; the operator only after repeated failures) | operator (the operator puts it back and calls trainer/next_episode); in simulation the simulator resets the fish"/>
  <arg name="swim_back_gait" default="$(eval find('asc_fish') + '/config/cpg_hand_gait.yaml' if arg('task') == 'task2' else 'best')"
       doc="reset:=swim_back: the CPG the fish swims back with: best (the best verified gait so far, before it the initial one) or a CPG parameter file; task2: the hand gait, since its trained gaits swim a curve the return cannot hold"/>
  <arg name="tracker" default="odom" doc="maestro only: odom (a tracker publishes fish/odom) | pose (tracker_odom from fish/tracker_pose) | tf (tracker_odom from the tf frame tracker_frame); docs/tracker.md"/>
  <arg name="tracker_frame" default="" doc="tracker:=tf: the tracked frame"/>
  <arg name="tracker_timeout" default="$(eval 0.1 if tracker == 'odom' else 0.25)" doc="s, maestro only: the oldest the tracked pose may be at a tick (tracker_odom's estimate is ~0.1 s behind: its delay plus the tracker's latency)"/>
  <arg name="sim_time" default="$(eval driver == 'sim')" doc="maestro: true against the rehearsal tank (launch/tank.launch, the clock)"/>
  <arg name="tank" default="" doc="graph: the tank's walls 'x_min x_max y_min y_max' (m); an episode whose nose comes within wall_margin of one ends there (a miss); empty: none"/>
  <arg name="wall_margin" default="0.2" doc="m, with tank:="/>

  <!-- Refuses an argument this file does not declare (roslaunch would ignore it) while roslaunch
       reads this file, before any node starts: launch_check ($(find) followed by a name resolves
       to the package's executable, as xacro's command does). -->
  <param name="launch_check/train" command="$(find asc_fish)/launch_check --launch-file $(dirname)/train.launch"/>

  <!-- A misspelt backend or task is refused by roslaunch. -->
  <arg name="backend_is_known" value="$(eval {'inproc': True, 'graph': True}[backend])"/>
  <arg name="task_is_known" value="$(eval {'task1': True, 'task2': True, 'task_waypoints': True, 'family': True}[task])"/>
  <arg name="driver_is_known" value="$(eval {'sim': True, 'maestro': True}[driver])"/>
  <arg name="reset_is_known" value="$(eval {'swim_back': True, 'operator': True}[reset])"/>
  <arg name="energy_source_is_known" value="$(eval {'measured': True, 'efforts': True, 'power': True}[energy_source])"/>
  <!-- The real fish trains through the graph only (nothing to roll out in process). -->
  <arg name="maestro_needs_graph" value="$(eval {True: True}[driver == 'sim' or backend == 'graph'])"/>

  <arg name="family_config" value="$(eval '--config ' + train_config if train_config else '')"/>
  <!-- The family: its sets trained in process (train_family; results_dir/family.yaml is the family file). -->
  <node if="$(eval task == 'family')" pkg="asc_fish" type="train_family" name="train_family" output="screen" required="true"
        args="--results $(arg results_dir) --family $(arg family) $(arg family_config) --init $(arg init) --seed $(arg seed) --threads $(arg threads) --model $(arg model) --quiet"/>

  <group unless="$(eval task == 'family')">
  <!-- The graph of one deterministic episode at a time (docs/graph.md): lockstep sim, cpg_global,
       sac_compensator and servo_mux. The trainer publishes /fish/target itself. -->
  <include file="$(find asc_fish)/launch/graph_episode.launch">
    <arg name="task" value="none"/>
    <arg name="driver" value="$(arg driver)"/>
    <arg name="port" value="$(arg port)"/>
    <arg name="maestro_params" value="$(arg maestro_params)"/>
    <arg name="model" value="$(arg model)"/>
    <arg name="sim_time" value="$(arg sim_time)"/>
    <arg name="tracker" value="$(arg tracker)"/>
    <arg name="tracker_frame" value="$(arg tracker_frame)"/>
  </include>

  <!-- energy_source power: the simulator meters its servo rail, and the compensator's reward is
       the meter's, as the trainer's episode energy. -->
  <param if="$(eval driver == 'sim')" name="mujoco_fish_sim/power_meter_rate" value="$(arg power_meter_rate)"/>
  <param name="sac_compensator/power_meter" value="$(eval energy_source == 'power')"/>
  <node pkg="asc_fish" type="trainer" name="trainer" output="screen" required="true">
    <param name="task" value="$(find asc_fish)/config/$(arg task).yaml"/>
    <param name="train_config" value="$(arg train_config)"/>
    <param name="init" value="$(arg init)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="threads" value="$(arg threads)"/>
    <param name="results_dir" value="$(arg results_dir)"/>
    <param name="backend" value="$(arg backend)"/>
    <param name="demo" value="$(arg demo)"/>
    <param name="real_fish" value="$(eval driver == 'maestro')"/>
    <param name="energy_source" value="$(arg energy_source)"/>
    <param name="start_tolerance" value="$(arg start_tolerance)"/>
    <param name="reset" value="$(eval reset if driver == 'maestro' else 'operator')"/>
    <param name="swim_back_gait" value="$(arg swim_back_gait)"/>
    <param name="model_path" value="$(arg model)"/>
    <param name="randomisation" value="$(arg randomisation)"/>
    <param name="tracker_timeout" value="$(arg tracker_timeout)"/>
    <param name="tank" type="str" value="$(arg tank)"/>
    <param name="wall_margin" value="$(arg wall_margin)"/>
  </node>

  <include if="$(arg record)" file="$(find asc_fish)/launch/record.launch">
    <arg name="task" value="$(arg task)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="dir" value="$(arg bag_dir)"/>
  </include>
  </group>
</launch>
