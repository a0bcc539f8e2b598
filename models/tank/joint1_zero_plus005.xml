<!--
  A rehearsal tank's fish (launch/tank.launch tank_model:=): models/fish.xml with joint1's servo
  zero 0.05 rad off: servo1 drives joint1 towards its command + 0.05 rad (WorldParams zero_joint1 =
  0.05), a servo mounted or calibrated a little off. In MuJoCo's terms the servo is K_p * (ctrl +
  zero - q): the default class's position servo (gain K_p = 4 on ctrl, bias -K_p on the angle) with
  the constant bias K_p * zero = 0.2 added. Everything else is models/fish.xml's
  (test/core/sim/tank_models_test.cpp checks it, and that applyWorldParams writes the same servo).
-->
<mujoco model="asc_fish">
  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>
  <!-- Water. Gravity is off: motion is planar and buoyancy balances weight. -->
  <option timestep="0.004" integrator="implicit" density="1000" viscosity="0.0009" gravity="0 0 0"/>
  <size nconmax="10" njmax="20"/>
  <visual>
    <global offwidth="1280" offheight="720"/>
  </visual>
  <default>
    <geom contype="0" conaffinity="0" mass="0" fluidshape="ellipsoid" rgba="0.85 0.45 0.15 1"/>
    <!-- Yaw joints, +-50 deg. Small damping and armature model the gearbox. -->
    <joint type="hinge" axis="0 0 1" range="-0.872664626 0.872664626" damping="0.002" armature="0.0005"/>
    <!-- Position servos, K_p = 4 (paper, IV-A). -->
    <position kp="4" ctrlrange="-0.872664626 0.872664626"/>
  </default>

  <worldbody>
    <light pos="0 0 4" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="0 0 0.05" pos="0 0 -0.3" rgba="0.2 0.35 0.5 1" fluidshape="none"/>
    <body name="head" pos="0 0 0">
      <joint name="root_x" type="slide" axis="1 0 0" range="-1000 1000" limited="false" damping="0" armature="0"/>
      <joint name="root_y" type="slide" axis="0 1 0" range="-1000 1000" limited="false" damping="0" armature="0"/>
      <joint name="root_yaw" type="hinge" axis="0 0 1" limited="false" damping="0" armature="0"/>
      <!-- L0: m 1.528 kg, l 0.291 m, c 0.18 m, I_z 290e-4 kg m^2 -->
      <inertial pos="-0.18 0 0" mass="1.528" diaginertia="0.0290 0.0290 0.0290"/>
      <!-- A streamlined head and trunk: a slender ellipsoid, 0.291 m long. -->
      <geom name="head_geom" type="ellipsoid" size="0.1455 0.035 0.06" pos="-0.1455 0 0"
            fluidcoef="0.3 0 0.5 3.0 0"/>
      <body name="link1" pos="-0.291 0 0">
        <joint name="joint1"/>
        <!-- L1: m 0.159, l 0.062, c 0.044, I_z 1.8e-4 -->
        <inertial pos="-0.044 0 0" mass="0.159" diaginertia="1.8e-4 1.8e-4 1.8e-4"/>
        <geom name="link1_geom" type="ellipsoid" size="0.031 0.028 0.05" pos="-0.031 0 0"
              fluidcoef="0.3 0 0.5 3.0 0"/>
        <body name="link2" pos="-0.062 0 0">
          <joint name="joint2"/>
          <!-- L2: m 0.159, l 0.062, c 0.044, I_z 1.8e-4 -->
          <inertial pos="-0.044 0 0" mass="0.159" diaginertia="1.8e-4 1.8e-4 1.8e-4"/>
          <geom name="link2_geom" type="ellipsoid" size="0.031 0.024 0.045" pos="-0.031 0 0"
                fluidcoef="0.3 0 0.5 3.0 0"/>
          <body name="link3" pos="-0.062 0 0">
            <joint name="joint3"/>
            <!-- L3: m 0.171, l 0.062, c 0.045, I_z 2.0e-4 -->
            <inertial pos="-0.045 0 0" mass="0.171" diaginertia="2.0e-4 2.0e-4 2.0e-4"/>
            <geom name="link3_geom" type="ellipsoid" size="0.031 0.018 0.035" pos="-0.031 0 0"
                  fluidcoef="0.3 0 0.5 3.0 0"/>
            <body name="link4" pos="-0.062 0 0">
              <joint name="joint4"/>
              <!-- L4 (tail): m 0.091, l 0.137, c 0.037, I_z 1.6e-4 -->
              <inertial pos="-0.037 0 0" mass="0.091" diaginertia="1.6e-4 1.6e-4 1.6e-4"/>
              <!-- Peduncle, then a caudal fin of real area (a thin plate 0.08 m long, 0.16 m tall). -->
              <geom name="peduncle_geom" type="ellipsoid" size="0.03 0.012 0.02" pos="-0.03 0 0"
                    fluidcoef="0.3 0 0.5 3.0 0"/>
              <geom name="fin_geom" type="box" size="0.0385 0.004 0.08" pos="-0.0985 0 0"
                    fluidcoef="1.0 0.25 0.5 1.0 0" rgba="0.95 0.6 0.2 1"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <!-- K_p * zero_joint1 = 4 * 0.05: the servo holds command + 0.05 rad. -->
    <general name="servo1" joint="joint1" biasprm="0.2 -4 0"/>
    <position name="servo2" joint="joint2"/>
    <position name="servo3" joint="joint3"/>
    <position name="servo4" joint="joint4"/>
  </actuator>
</mujoco>
