<launch>
  <!-- The controller graph (cpg_global, sac_compensator, servo_mux) on either the simulator or the
       real fish, with the same topics:
         roslaunch asc_fish run.launch driver:=sim task:=task1
         roslaunch asc_fish run.launch driver:=maestro port:=/dev/ttyACM0 task:=task2
       Names are relative: inside <group ns="fish_a"> every topic, service and tf frame of the graph
       lives under fish_a/ (set frame_prefix to keep the tf frames apart too).

       What may die, and what then happens:
       - cpg_global and sac_compensator are respawned (respawn_delay), never required. While the
         compensator is gone servo_mux runs the CPG alone (cpg_only, after compensation_timeout);
         while the CPG is gone it takes the servos to the safe pose at their rated speed. The
         respawned node reloads its parameters and policy, and the mux resumes.
       - servo_driver is respawned too (servo_driver.launch): while it is gone the Maestro holds its
         last target, and the new driver starts its rate limit where the board reports the servos.
       - servo_mux, the simulator and fish_goal are required: the mux is the only safety layer
         between the controllers and the servos (a graph without it must stop; on the real fish the
         driver's own watchdog then takes the servos to the safe pose at the rated speed), the
         simulator is the fish, and fish_goal refuses a run whose trained controller files do not
         exist, and stops the fish after the route (on_done) and before a wall (tank). -->
  <arg name="driver" default="sim" doc="sim | maestro"/>
  <arg name="port" default="/dev/ttyACM0" doc="maestro only: the board's command port"/>
  <arg name="task" default="task1" doc="the goal: config/TASK.yaml (task1: (4, 0); task2: (2.5, 2.5))"/>
  <arg name="cpg_params" default="$(find asc_fish)/config/cpg_global.yaml"/>
  <arg name="sac_params" default="$(find asc_fish)/config/sac.yaml"/>
  <arg name="k_l" default="" doc="rad, the compensator's action scale; empty: the policy file's own (its training's summary.json k_l: 0.02 for task 1, 0.1 for task 2); set, a policy of another scale is refused"/>
  <arg name="mux_params" default="$(find asc_fish)/config/servo_mux.yaml"/>
  <arg name="maestro_params" default="$(find asc_fish)/config/maestro.yaml"/>
  <arg name="tracker" default="odom" doc="maestro only: odom (a tracker publishes fish/odom) | pose (tracker_odom from fish/tracker_pose, e.g. the rehearsal tank's) | tf (tracker_odom from the tf frame tracker_frame); docs/tracker.md"/>
  <arg name="tracker_frame" default="" doc="tracker:=tf: the tracked frame"/>
  <arg name="sim_time" default="$(eval arg('driver') == 'sim')" doc="the simulator is the clock (/clock); false to run several simulated fish in one roscore"/>
  <arg name="model" default="$(find asc_fish)/models/fish.xml" doc="driver:=sim: the MuJoCo model (e.g. one fit_model wrote)"/>
  <arg name="frame_prefix" default="fish/" doc="tf frames of the simulated fish: PREFIXhead, PREFIXlink1..4"/>
  <arg name="respawn_delay" default="1.0" doc="s before a crashed controller is started again"/>
  <!-- The controller: "trained" loads cpg_params.yaml and policy.bin from a training run's results
       folder (train.launch's default folder for this task and seed 1); "hand" runs the hand gait
       with no compensator. -->
  <arg name="controller" default="trained" doc="trained | hand"/>
  <arg name="results_dir" default="$(env HOME)/.ros/asc_fish_results/$(arg task)_seed1"/>
  <arg name="params_file" default="$(eval results_dir + '/cpg_params.yaml' if controller == 'trained' else find('asc_fish') + '/config/cpg_hand_gait.yaml')"/>
  <arg name="policy" default="$(eval results_dir + '/policy.bin' if controller == 'trained' else '')" doc="the compensator's policy file; none: the CPG alone"/>
  <!-- A path trained by sub-goals (train_path): the goal follows the path's waypoints in turn and
       cpg_global and sac_compensator switch to the segment of the waypoint in force. -->
  <arg name="path_dir" default="" doc="a path results folder (train_path --results DIR): one controller per waypoint; replaces task, results_dir, params_file and policy"/>
  <arg name="on_path" value="$(eval path_dir != '')"/>
  <arg name="retries" default="1" doc="how often fish_goal swims again for a missed waypoint (finish line crossed outside the reach radius) before the next one; 0: hand over at once"/>

  <!-- After the route, and near a wall (docs/run.md): fish_goal stops the fish with fish/estop
       (servo_mux and servo_driver take the servos to the safe pose at the rated speed). -->
  <arg name="on_done" default="stop" doc="stop | hold | continue: after the last waypoint, the servos to the safe pose (the fish glides to rest); station-keeping at it; swim on"/>
  <arg name="hold_radius" default="0.3" doc="m, on_done:=hold: stopped within it of the last waypoint; farther, the controller swims back to within half of it"/>
  <arg name="tank" default="" doc="the geofence 'x_min x_max y_min y_max' (m, the tracker's world frame): the fish is stopped (latched until a new route) when its nose comes within fence_margin of a wall; empty: none"/>
  <arg name="fence_margin" default="0.6" doc="m, with tank: the nose's distance to a wall at which the fish is stopped (from 0.3 m/s it glides on 0.25 m in 2 s, 0.5 m in 10 s)"/>

  <!-- Refuses an argument this file does not declare (roslaunch would ignore it) while roslaunch
       reads this file, before any node starts: launch_check; with driver:=maestro also a call that
       names no controller. -->
  <arg name="maestro_choice" value="$(eval 'controller,results_dir,params_file,path_dir' if driver == 'maestro' else '')"/>
  <param name="launch_check/run" command="$(find asc_fish)/launch_check --launch-file $(dirname)/run.launch --require-one-of '$(arg maestro_choice)' --reason 'driver:=maestro drives a real fish with the controller you name'"/>

  <!-- Refuse a misspelt driver or controller instead of silently starting neither. -->
  <arg name="driver_is_known" value="$(eval {'sim': True, 'maestro': True}[driver])"/>
  <arg name="controller_is_known" value="$(eval {'trained': True, 'hand': True}[controller])"/>
  <arg name="tracker_is_known" value="$(eval {'odom': True, 'pose': True, 'tf': True}[tracker])"/>

  <!-- In simulation the mux runs on sim time and follows resets; on the fish, wall time. -->
  <param name="/use_sim_time" value="$(arg sim_time)"/>

  <!-- The goal, latched, in the world frame; first, so that a missing controller is the one line
       the user reads. -->
  <node pkg="asc_fish" type="fish_goal" name="fish_goal" output="screen" required="true" unless="$(arg on_path)">
    <param name="task" value="$(find asc_fish)/config/$(arg task).yaml"/>
    <param name="retries" value="$(arg retries)"/>
    <param name="on_done" value="$(arg on_done)"/>
    <param name="hold_radius" value="$(arg hold_radius)"/>
    <param name="tank" value="$(arg tank)"/>
    <param name="fence_margin" value="$(arg fence_margin)"/>
    <!-- Always set (an empty list for the hand gait): a private parameter of an earlier run stays on
         the parameter server. -->
    <rosparam param="required_files" subst_value="true">$(eval str([params_file] + ([policy] if policy not in ('', 'none') else [])) if controller == 'trained' else '[]')</rosparam>
    <param name="missing_hint" value="no trained controller in $(arg results_dir). Train one with `roslaunch asc_fish train.launch task:=$(arg task) results_dir:=$(arg results_dir)`, or swim the hand gait with `roslaunch asc_fish run.launch controller:=hand`"/>
  </node>
  <node pkg="asc_fish" type="fish_goal" name="fish_goal" output="screen" required="true" if="$(arg on_path)">
    <param name="path_dir" value="$(arg path_dir)"/>
    <param name="retries" value="$(arg retries)"/>
    <param name="on_done" value="$(arg on_done)"/>
    <param name="hold_radius" value="$(arg hold_radius)"/>
    <param name="tank" value="$(arg tank)"/>
    <param name="fence_margin" value="$(arg fence_margin)"/>
    <rosparam param="required_files" subst_value="true">$(eval str([path_dir + '/segments.yaml']))</rosparam>
    <param name="missing_hint" value="no path controller in $(arg path_dir). Train one with `train_path --task config/task_waypoints.yaml --results $(arg path_dir)`"/>
  </node>

  <group if="$(eval driver == 'sim')">
    <!-- The simulator in real time, on sim time (it is the clock) unless sim_time:=false. -->
    <include file="$(find asc_fish)/launch/sim.launch">
      <arg name="mode" value="paced"/>
      <arg name="use_sim_time" value="$(arg sim_time)"/>
      <arg name="frame_prefix" value="$(arg frame_prefix)"/>
      <arg name="model" value="$(arg model)"/>
    </include>
  </group>
  <group if="$(eval driver == 'maestro')">
    <include file="$(find asc_fish)/launch/servo_driver.launch">
      <arg name="port" value="$(arg port)"/>
      <arg name="config" value="$(arg maestro_params)"/>
    </include>
    <!-- The fish's pose from a motion-capture or camera tracker (docs/tracker.md), as in
         graph_episode.launch. -->
    <node if="$(eval tracker != 'odom')" pkg="asc_fish" type="tracker_odom" name="tracker_odom"
          output="screen" required="true">
      <param name="source" value="$(arg tracker)"/>
      <param if="$(eval tracker == 'tf')" name="tf_child" value="$(arg tracker_frame)"/>
    </node>
  </group>

  <node pkg="asc_fish" type="cpg_global" name="cpg_global" output="screen"
        respawn="true" respawn_delay="$(arg respawn_delay)">
    <rosparam command="load" file="$(arg cpg_params)"/>
    <param name="params_file" value="$(arg params_file)" unless="$(arg on_path)"/>
    <param name="path_dir" value="$(arg path_dir)" if="$(arg on_path)"/>
    <param name="file_wait" value="2.0"/>
  </node>
  <node pkg="asc_fish" type="sac_compensator" name="sac_compensator" output="screen"
        respawn="true" respawn_delay="$(arg respawn_delay)">
    <rosparam command="load" file="$(arg sac_params)"/>
    <param if="$(eval k_l != '')" name="k_l" value="$(arg k_l)"/>
    <param name="policy_file" value="$(arg policy)" if="$(eval policy not in ('', 'none') and not on_path)"/>
    <param name="path_dir" value="$(arg path_dir)" if="$(arg on_path)"/>
    <param name="file_wait" value="2.0"/>
    <!-- tracker_odom's estimate is about 0.1 s behind the tick: with the default 0.1 s every tick
         would find the pose stale and compensate zero. -->
    <param if="$(eval driver == 'maestro' and tracker != 'odom')" name="input_timeout" value="0.25"/>
    <!-- The hand gait runs open loop, and so does a trained CPG given with policy:=none: the
         compensator outputs zero (summary.json's final_uses_compensator false: the best verified
         controller was the CPG alone). -->
    <param name="active" value="$(eval on_path or (controller != 'hand' and policy not in ('', 'none')))"/>
  </node>
  <include file="$(find asc_fish)/launch/servo_mux.launch">
    <arg name="config" value="$(arg mux_params)"/>
    <arg name="restart_on_clock_jump" value="$(eval driver == 'sim')"/>
    <!-- The compensator bounds its output at its policy's K_l; the mux's own bound must not cut
         task 2's K_l = 0.1 rad to config/servo_mux.yaml's 0.03 (in process it is widened to K_l). -->
    <arg name="compensation_limit" value="0.1"/>
  </include>
</launch>
