<launch>
  <!-- The rehearsal tank (docs/tank.md): a simulated "real" fish for the lab's side of a real-fish
       training or run,
         roslaunch asc_fish tank.launch [tank_model:=...] [servo_zero_offsets:="0.05 0 0 0"] [time_scale:=5]
       against train.launch / run.launch driver:=maestro sim_time:=true tracker:=pose port:=$(arg port).
       - the board: an emulated Pololu Maestro on a pseudo-terminal linked at `port`; servo_driver
         drives it, and the angles its targets mean (through maestro_params, the lab's calibration)
         are what the tank's servos are told to hold;
       - the fish: mujoco_fish_sim in tank/ on a model of its own (tank_model, not the model trained
         on), each servo's zero offset, walls that keep the nose in, paced at time_scale x real time
         on sim time (it publishes /clock, so the whole graph runs with /use_sim_time true);
       - the power meter: the servo rail's voltage and current on /fish/power_meter;
       - the tracker: tank_tracker's motion capture of the true pose (its own rate, noise, latency,
         dropouts) on /fish/tracker_pose, geometry_msgs/PoseStamped, for the lab's tracker_odom
         (tracker:=pose on the lab's side); tracker:=perfect puts the truth on /fish/odom. -->
  <arg name="tank_model" default="$(find asc_fish)/models/tank/fluid_plus25.xml"
       doc="the tank fish's MuJoCo model (models/tank/: fluid_plus25.xml, kp_minus20.xml, joint1_zero_plus005.xml; models/fish.xml: the nominal fish)"/>
  <arg name="servo_zero_offsets" default="0 0 0 0" doc="rad, joint1..joint4: where each tank servo's zero really is"/>
  <arg name="tank" default="-1.5 5.5 -2 4" doc="the walls, 'x_min x_max y_min y_max' (m); holds task1 and task2 with 1.5 m to spare"/>
  <arg name="time_scale" default="1" doc="the tank runs at this many times real time (sim time); 0: as fast as it can"/>
  <arg name="port" default="/tmp/asc_fish_tank/ttyACM0" doc="the emulated board's port (a link to a pty): servo_driver's port:="/>
  <arg name="maestro_params" default="$(find asc_fish)/config/maestro.yaml" doc="the calibration that turns the board's pulses into tank servo angles"/>
  <arg name="power_meter_rate" default="100" doc="Hz: the servo rail's meter on /fish/power_meter (sensor_msgs/BatteryState); 0: none"/>
  <arg name="rail_voltage" default="6.0" doc="V, the servo rail"/>
  <arg name="power_meter_noise" default="0.0" doc="A, the current's standard deviation"/>
  <arg name="power_meter_seed" default="1"/>
  <arg name="tracker" default="mocap" doc="mocap: tank_tracker's motion capture on /fish/tracker_pose (the lab runs tracker_odom: tracker:=pose); perfect: the true pose on /fish/odom at the control rate"/>
  <arg name="tracker_rate" default="25.0" doc="Hz, mocap"/>
  <arg name="position_noise" default="0.003" doc="m, mocap: per axis"/>
  <arg name="heading_noise" default="0.02" doc="rad, mocap"/>
  <arg name="latency" default="0.03" doc="s, mocap: from a pose's stamp to its publication"/>
  <arg name="dropout_probability" default="0.02" doc="mocap: per sample"/>
  <arg name="dropout_burst" default="0.2" doc="s, mocap: how long a dropout lasts"/>
  <arg name="tracker_seed" default="1" doc="mocap: the noise and dropout draws"/>
  <arg name="start_x" default="0.0" doc="m: where the operator first puts the fish"/>
  <arg name="start_y" default="0.0"/>
  <arg name="start_yaw" default="0.0"/>
  <arg name="time_scale_ok" value="$(eval {True: True}[0 &lt;= float(time_scale) &lt;= 1000])"/>
  <arg name="tracker_is_known" value="$(eval {'mocap': True, 'perfect': True}[tracker])"/>

  <param name="/use_sim_time" value="true"/>

  <!-- Refuses an argument this file does not declare (roslaunch would ignore it) while roslaunch
       reads this file, before any node starts: launch_check. -->
  <param name="launch_check/tank" command="$(find asc_fish)/launch_check --launch-file $(dirname)/tank.launch"/>

  <node pkg="asc_fish" type="emulated_maestro.py" name="tank_maestro" required="true"
        args="--link $(arg port) --publish /tank/fish/servo_command --calibration $(arg maestro_params)"/>

  <group ns="tank">
    <node pkg="asc_fish" type="mujoco_fish_sim" name="mujoco_fish_sim" required="true">
      <rosparam command="load" file="$(find asc_fish)/config/sim.yaml"/>
      <param name="model_path" value="$(arg tank_model)"/>
      <param name="mode" value="paced"/>
      <param name="real_time_factor" value="$(arg time_scale)"/>
      <param name="servo_zero_offsets" type="str" value="$(arg servo_zero_offsets)"/>
      <param name="tank" type="str" value="$(arg tank)"/>
      <param name="start_x" value="$(arg start_x)"/>
      <param name="start_y" value="$(arg start_y)"/>
      <param name="start_yaw" value="$(arg start_yaw)"/>
      <param name="frame_prefix" value="tank/"/>
      <param name="power_meter_rate" value="$(arg power_meter_rate)"/>
      <param name="rail_voltage" value="$(arg rail_voltage)"/>
      <param name="power_meter_noise" value="$(arg power_meter_noise)"/>
      <param name="power_meter_seed" value="$(arg power_meter_seed)"/>
      <remap from="fish/power_meter" to="/fish/power_meter"/>
      <!-- The truth: what the tracker sees, or with tracker:=perfect the lab's odometry itself. -->
      <remap from="fish/odom" to="$(eval 'truth/odom' if tracker == 'mocap' else '/fish/odom')"/>
    </node>
    <node if="$(eval tracker == 'mocap')" pkg="asc_fish" type="tank_tracker" name="tank_tracker" required="true">
      <param name="rate" value="$(arg tracker_rate)"/>
      <param name="position_noise" value="$(arg position_noise)"/>
      <param name="heading_noise" value="$(arg heading_noise)"/>
      <param name="latency" value="$(arg latency)"/>
      <param name="dropout_probability" value="$(arg dropout_probability)"/>
      <param name="dropout_burst" value="$(arg dropout_burst)"/>
      <param name="seed" value="$(arg tracker_seed)"/>
      <remap from="fish/tracker_pose" to="/fish/tracker_pose"/>
    </node>
  </group>
</launch>
