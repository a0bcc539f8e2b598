<launch>
  <!-- One simulated episode at a time through the ROS graph, deterministic (docs/graph.md):
         mujoco_fish_sim (lockstep, the clock) -> cpg_global (one command per joint state)
         -> sac_compensator (one compensation per CPG command, the policy's mean action)
         -> servo_mux (one servo command per CPG command, after its compensation) -> the sim.
       An episode starts with mujoco_fish_sim/reset (asc_fish/ResetSim): the first state of the new
       episode is marked, and cpg_global, sac_compensator and servo_mux restart with it, so the
       episode equals core Rollout::run() with the same CPG parameters, policy and mux config
       (test/ros/graph_matches_inproc.test). Included by the test and by the trainer's graph backend:
         roslaunch asc_fish graph_episode.launch params_file:=... policy_file:=... task:=task1 -->
  <arg name="params_file" default="$(find asc_fish)/config/cpg_hand_gait.yaml"/>  <!-- CPG parameters -->
  <arg name="policy_file" default=""/>   <!-- compensator policy (Compensator::save); "" = untrained -->
  <arg name="k_l" default="0.02"/>       <!-- rad, the compensator's action scale (must match the policy) -->
  <arg name="task" default="task1"/>     <!-- config/TASK.yaml's goal (task1: (4, 0); task2: (2.5, 2.5)); none: publish no target -->

  <arg name="driver" default="sim" doc="sim: the lockstep simulator; maestro: the real fish through servo_driver"/>
  <arg name="port" default="/dev/ttyACM0" doc="maestro only"/>
  <arg name="maestro_params" default="$(find asc_fish)/config/maestro.yaml"/>
  <arg name="model" default="$(find asc_fish)/models/fish.xml" doc="driver:=sim: the MuJoCo model"/>
  <arg name="sim_time" default="$(eval driver == 'sim')" doc="/use_sim_time; maestro: true against the rehearsal tank (launch/tank.launch), which is the clock"/>
  <arg name="tracker" default="odom" doc="maestro only: odom: a tracker publishes fish/odom itself; pose: tracker_odom from fish/tracker_pose (geometry_msgs/PoseStamped: vrpn_client_ros, OptiTrack, Vicon, the tank's tank_tracker); tf: tracker_odom from the tf frame tracker_frame (apriltag_ros)"/>
  <arg name="tracker_frame" default="" doc="tracker:=tf: the tracked tf frame"/>
  <!-- Refuses an argument this file does not declare (roslaunch would ignore it) while roslaunch
       reads this file, before any node starts: launch_check ($(find) followed by a name resolves
       to the package's executable, as xacro's command does). -->
  <param name="launch_check/graph_episode" command="$(find asc_fish)/launch_check --launch-file $(dirname)/graph_episode.launch"/>
  <arg name="driver_is_known" value="$(eval {'sim': True, 'maestro': True}[driver])"/>
  <arg name="tracker_is_known" value="$(eval {'odom': True, 'pose': True, 'tf': True}[tracker])"/>
  <param name="/use_sim_time" value="$(arg sim_time)"/>

  <include if="$(eval driver == 'sim')" file="$(find asc_fish)/launch/sim.launch">
    <arg name="mode" value="lockstep"/>
    <arg name="model" value="$(arg model)"/>
  </include>
  <!-- The real fish: the servo driver instead of the simulator, wall time, the pose from a tracker. -->
  <include if="$(eval driver == 'maestro')" file="$(find asc_fish)/launch/servo_driver.launch">
    <arg name="port" value="$(arg port)"/>
    <arg name="config" value="$(arg maestro_params)"/>
  </include>

  <!-- The real fish's pose from a motion-capture or camera tracker (docs/tracker.md). -->
  <node if="$(eval driver == 'maestro' and tracker != 'odom')" pkg="asc_fish" type="tracker_odom" name="tracker_odom"
        output="screen" required="true">
    <param name="source" value="$(arg tracker)"/>
    <param if="$(eval tracker == 'tf')" name="tf_child" value="$(arg tracker_frame)"/>
  </node>

  <node pkg="asc_fish" type="cpg_global" name="cpg_global" output="screen" required="true">
    <rosparam command="load" file="$(find asc_fish)/config/cpg_global.yaml"/>
    <param name="trigger" value="state"/>
    <param name="params_file" value="$(arg params_file)"/>
  </node>

  <node pkg="asc_fish" type="sac_compensator" name="sac_compensator" output="screen" required="true">
    <rosparam command="load" file="$(find asc_fish)/config/sac.yaml"/>
    <param name="k_l" value="$(arg k_l)"/>
    <param name="policy_file" value="$(arg policy_file)"/>
    <param name="deterministic" value="true"/>
    <param name="learning" value="false"/>
    <!-- Answer each tick with the state of that tick, whatever order the messages arrive in. On the
         real fish the tracker's stamps are not the driver's: the newest fresh state is used. -->
    <param name="wait_for_state" value="$(eval driver == 'sim')"/>
    <!-- tracker_odom's estimate is about 0.1 s behind the tick (its delay plus the tracker's
         latency): with the default 0.1 s every tick would find the pose stale and compensate zero. -->
    <param if="$(eval driver == 'maestro' and tracker != 'odom')" name="input_timeout" value="0.25"/>
  </node>

  <node pkg="asc_fish" type="servo_mux" name="servo_mux" output="screen" required="true">
    <rosparam command="load" file="$(find asc_fish)/config/servo_mux.yaml"/>
    <param name="trigger" value="cpg"/>
    <param name="wait_for_compensation" value="true"/>
    <!-- Sim time stands still while the mux waits, so waiting costs nothing but wall time; a short
         wait on a loaded machine would send a tick without its compensation. -->
    <param name="compensation_wait" value="$(eval 1.0 if driver == 'sim' else 0.05)"/>
    <param name="restart_on_clock_jump" value="$(eval driver == 'sim')"/>
    <!-- A real fish is held from the start: the trainer releases it when an episode starts (the CPG
         runs as soon as it is up, before the trainer's own hold arrives). -->
    <param name="start_estopped" value="$(eval driver == 'maestro')"/>
    <!-- In process the mux's bound is widened to the compensator's K_l (at most 0.1 rad in the
         shipped configs, task 2's); a bound above K_l never binds, so K_l = 0.02 trains as before. -->
    <param name="compensation_limit" value="0.1"/>
  </node>

  <node if="$(eval task != 'none')" pkg="asc_fish" type="fish_goal" name="fish_goal" output="screen" required="true">
    <param name="task" value="$(find asc_fish)/config/$(arg task).yaml"/>
    <!-- The episode is the trainer's Task, which hands over at a miss; its end is the trainer's
         (or the test's) to call, and the next reset must find the servos free, not stopped. -->
    <param name="retries" value="0"/>
    <param name="on_done" value="continue"/>
  </node>
</launch>
