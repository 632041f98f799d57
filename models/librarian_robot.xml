<!--
  The UJI librarian robot for MuJoCo 2.2.2: a holonomic base (Nomad XR4000 class, 0.6 m
  across), the Mitsubishi PA-10 7-DOF arm, a JR3-class wrist force/torque sensor, a
  parallel-jaw gripper with a long left nail, and an eye-in-hand stereo head (90 mm baseline).

  The arm's numbers are those of pa10.urdf (manufacturer data set: 0.315/0.450/0.500/0.080 m);
  keep the two files consistent, tests/kinematics checks them against each other.

  Actuation: every joint has a motor whose torque the simulation backend computes each physics
  step (a position-tracking velocity servo, as the PA-10 servo amplifier); ctrlrange holds the
  effort limits. The model can be loaded on its own (mujoco-testxml) or included by a scene.

  Contact groups: the robot's geoms have contype 2, conaffinity 1, so they touch the world
  (contype 1) but never each other.

  Gripper (why these sizes): books are 1-8 cm wide with 0-5 mm gaps, so the jaws open to
  100 mm (two 50 mm finger strokes); the nails are 0.3 mm thick spring-steel plates, thin enough
  for the generator's free gaps (0.5 mm up), ending in a wedge (two 2 mm bevels, thin boxes turned
  4.3 degrees) that parts pressed books (0.2 mm apart), 30 mm tall; the left nail is 25 mm longer
  than the right one (55 mm against 30 mm),
  so it enters its gap and advances the paper's 2 cm before the right nail meets the spine.
  The finger plates and nails have contact priority with stiff contacts (solref 4 ms): the
  fingers are light, and MuJoCo's default 20 ms contact let a 35 N grip sink the nails more
  than a millimetre into a book's sides; with priority their own friction applies too.
-->
<mujoco model="librarian_robot">
  <compiler angle="radian" autolimits="false"/>
  <option timestep="0.001" integrator="Euler" cone="elliptic" impratio="10" solver="Newton"
          tolerance="1e-10" iterations="100"/>

  <default>
    <default class="robot">
      <geom contype="2" conaffinity="1" rgba="0.85 0.85 0.82 1" friction="0.6 0.005 0.0001"/>
      <joint limited="true" damping="0.5" armature="0.05"/>
      <motor ctrllimited="true"/>
    </default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1"/>
    </default>
  </default>

  <worldbody>
    <body name="base" pos="0 0 0" childclass="robot">
      <joint name="base_x" type="slide" axis="1 0 0" limited="false" damping="50" armature="0"/>
      <joint name="base_y" type="slide" axis="0 1 0" limited="false" damping="50" armature="0"/>
      <joint name="base_yaw" type="hinge" axis="0 0 1" limited="false" damping="20" armature="0"/>
      <inertial pos="0 0 0.3" mass="120" diaginertia="6.5 6.5 5.4"/>
      <geom name="base_body" type="cylinder" size="0.3 0.285" pos="0 0 0.315" rgba="0.25 0.27 0.30 1"/>
      <geom name="base_bumper" class="visual" type="cylinder" size="0.305 0.02" pos="0 0 0.06" rgba="0.1 0.1 0.1 1"/>
      <site name="base_frame" pos="0 0 0" size="0.01"/>

      <body name="pa10_base" pos="0.12 0 0.6">
        <inertial pos="0 0 0.05" mass="5.0" diaginertia="0.0150 0.0150 0.0203"/>
        <geom name="pa10_pedestal" type="cylinder" size="0.09 0.05" pos="0 0 0.05"/>

        <body name="link1" pos="0 0 0.1">
          <joint name="S1" axis="0 0 1" range="-3.0892 3.0892"/>
          <inertial pos="0 0 0.1" mass="9.8" diaginertia="0.0933 0.0933 0.0397"/>
          <geom name="link1_geom" type="cylinder" size="0.085 0.1" pos="0 0 0.1"/>

          <body name="link2" pos="0 0 0.215">
            <joint name="S2" axis="0 1 0" range="-1.6406 1.6406"/>
            <inertial pos="0 0 0.12" mass="8.4" diaginertia="0.0992 0.0992 0.0269"/>
            <geom name="link2_geom" type="capsule" size="0.07" fromto="0 0 0.06 0 0 0.17"/>

            <body name="link3" pos="0 0 0.2">
              <joint name="S3" axis="0 0 1" range="-3.0369 3.0369"/>
              <inertial pos="0 0 0.125" mass="3.5" diaginertia="0.0225 0.0225 0.00858"/>
              <geom name="link3_geom" type="capsule" size="0.06" fromto="0 0 0.03 0 0 0.19"/>

              <body name="link4" pos="0 0 0.25">
                <joint name="E1" axis="0 1 0" range="-2.3911 2.3911"/>
                <inertial pos="0 0 0.12" mass="4.3" diaginertia="0.0368 0.0368 0.00908"/>
                <geom name="link4_geom" type="capsule" size="0.055" fromto="0 0 0.06 0 0 0.2"/>

                <body name="link5" pos="0 0 0.25">
                  <joint name="E2" axis="0 0 1" range="-4.4506 4.4506"/>
                  <inertial pos="0 0 0.125" mass="3.5" diaginertia="0.0209 0.0209 0.00529"/>
                  <geom name="link5_geom" type="capsule" size="0.05" fromto="0 0 0.03 0 0 0.19"/>

                  <body name="link6" pos="0 0 0.25">
                    <joint name="W1" axis="0 1 0" range="-2.8798 2.8798"/>
                    <inertial pos="0 0 0.04" mass="1.5" diaginertia="0.00274 0.00274 0.00188"/>
                    <geom name="link6_geom" type="cylinder" size="0.045 0.03" pos="0 0 0.035"/>

                    <body name="link7" pos="0 0 0.08">
                      <joint name="W2" axis="0 0 1" range="-4.4506 4.4506"/>
                      <inertial pos="0 0 -0.005" mass="0.24" diaginertia="0.000114 0.000114 0.000192"/>
                      <geom name="flange_geom" class="visual" type="cylinder" size="0.04 0.005" pos="0 0 -0.005"/>
                      <site name="flange" pos="0 0 0" size="0.005"/>

                      <!-- stereo head: frame C between the lenses; cameras look along +z -->
                      <site name="camera" pos="0 -0.1 0.06" size="0.005"/>
                      <camera name="camera_left" pos="-0.045 -0.1 0.06" xyaxes="1 0 0 0 -1 0" fovy="24.4"/>
                      <camera name="camera_right" pos="0.045 -0.1 0.06" xyaxes="1 0 0 0 -1 0" fovy="24.4"/>
                      <geom name="stereo_head" class="visual" type="box" size="0.07 0.02 0.02" pos="0 -0.1 0.035" rgba="0.15 0.15 0.18 1"/>
                      <geom name="stereo_mount" class="visual" type="box" size="0.015 0.04 0.01" pos="0 -0.06 0.01" rgba="0.15 0.15 0.18 1"/>

                      <!-- JR3-class six-axis sensor between flange and gripper -->
                      <body name="ft_sensor" pos="0 0 0">
                        <inertial pos="0 0 0.015" mass="0.3" diaginertia="0.000200 0.000200 0.000240"/>
                        <geom name="ft_sensor_geom" type="cylinder" size="0.04 0.015" pos="0 0 0.015" rgba="0.3 0.3 0.3 1"/>

                        <body name="gripper_base" pos="0 0 0.03">
                          <site name="ft_frame" pos="0 0 0" size="0.005"/>
                          <site name="tcp" pos="0 0 0.17" size="0.004" rgba="1 0 0 1"/>
                          <inertial pos="0 0 0.03" mass="0.8" diaginertia="0.00150 0.00100 0.00200"/>
                          <geom name="palm" type="box" size="0.07 0.025 0.025" pos="0 0 0.025" rgba="0.2 0.2 0.22 1"/>

                          <body name="finger_left" pos="0 0 0.05">
                            <joint name="finger_left" type="slide" axis="-1 0 0" range="0 0.05" damping="2" armature="0.01"/>
                            <inertial pos="-0.002 0 0.05" mass="0.08" diaginertia="0.00006 0.00006 0.00001"/>
                            <geom name="finger_left_plate" priority="1" solref="0.004 1" type="box" size="0.002 0.015 0.045" pos="-0.002 0 0.045" condim="4" friction="1.0 0.005 0.0001"/>
                            <geom name="nail_left" priority="1" solref="0.004 1" type="box" size="0.00015 0.015 0.0265" pos="-0.00015 0 0.1165" rgba="0.7 0.7 0.75 1" friction="0.3 0.005 0.0001"/>
                            <!-- the tip: two 2 mm bevels meeting in an edge on the nail's centre line (a wedge) -->
                            <geom name="nail_left_tip_left" priority="1" solref="0.004 1" type="box" size="0.00002 0.015 0.0010028" pos="-0.0002051 0 0.1439985" quat="0.9992996 0 0.0374212 0" rgba="0.7 0.7 0.75 1" friction="0.3 0.005 0.0001"/>
                            <geom name="nail_left_tip_right" priority="1" solref="0.004 1" type="box" size="0.00002 0.015 0.0010028" pos="-0.0000949 0 0.1439985" quat="0.9992996 0 -0.0374212 0" rgba="0.7 0.7 0.75 1" friction="0.3 0.005 0.0001"/>
                          </body>
                          <body name="finger_right" pos="0 0 0.05">
                            <joint name="finger_right" type="slide" axis="1 0 0" range="0 0.05" damping="2" armature="0.01"/>
                            <inertial pos="0.002 0 0.05" mass="0.08" diaginertia="0.00006 0.00006 0.00001"/>
                            <geom name="finger_right_plate" priority="1" solref="0.004 1" type="box" size="0.002 0.015 0.045" pos="0.002 0 0.045" condim="4" friction="1.0 0.005 0.0001"/>
                            <geom name="nail_right" priority="1" solref="0.004 1" type="box" size="0.00015 0.015 0.014" pos="0.00015 0 0.104" rgba="0.7 0.7 0.75 1" friction="0.3 0.005 0.0001"/>
                            <geom name="nail_right_tip_left" priority="1" solref="0.004 1" type="box" size="0.00002 0.015 0.0010028" pos="0.0000949 0 0.1189985" quat="0.9992996 0 0.0374212 0" rgba="0.7 0.7 0.75 1" friction="0.3 0.005 0.0001"/>
                            <geom name="nail_right_tip_right" priority="1" solref="0.004 1" type="box" size="0.00002 0.015 0.0010028" pos="0.0002051 0 0.1189985" quat="0.9992996 0 -0.0374212 0" rgba="0.7 0.7 0.75 1" friction="0.3 0.005 0.0001"/>
                          </body>
                        </body>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="base_x" joint="base_x" class="robot" ctrlrange="-2000 2000"/>
    <motor name="base_y" joint="base_y" class="robot" ctrlrange="-2000 2000"/>
    <motor name="base_yaw" joint="base_yaw" class="robot" ctrlrange="-800 800"/>
    <motor name="S1" joint="S1" class="robot" ctrlrange="-232 232"/>
    <motor name="S2" joint="S2" class="robot" ctrlrange="-232 232"/>
    <motor name="S3" joint="S3" class="robot" ctrlrange="-100 100"/>
    <motor name="E1" joint="E1" class="robot" ctrlrange="-100 100"/>
    <motor name="E2" joint="E2" class="robot" ctrlrange="-14.5 14.5"/>
    <motor name="W1" joint="W1" class="robot" ctrlrange="-14.5 14.5"/>
    <motor name="W2" joint="W2" class="robot" ctrlrange="-14.5 14.5"/>
    <motor name="finger_left" joint="finger_left" class="robot" ctrlrange="-40 40"/>
    <motor name="finger_right" joint="finger_right" class="robot" ctrlrange="-40 40"/>
  </actuator>

  <sensor>
    <force name="ft_force" site="ft_frame"/>
    <torque name="ft_torque" site="ft_frame"/>
  </sensor>
</mujoco>
