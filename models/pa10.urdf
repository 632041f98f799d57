<?xml version="1.0"?>
<!--
  Mitsubishi PA-10 7-DOF arm with the librarian robot's wrist tooling.

  Link lengths: the manufacturer-supplied data set used by the OpenHRP and Choreonoid PA10
  models (shoulder 0.315 m, upper arm 0.450 m, forearm 0.500 m, wrist to flange 0.080 m),
  see shared/DESIGN.md section 6. Joint limits (deg): S1 +-177, S2 +-94, S3 +-174, E1 +-137,
  E2 +-255, W1 +-165, W2 +-255. Link masses 9.8, 8.4, 3.5, 4.3, 3.5, 1.5, 0.24 kg with
  cylinder inertias. Velocity limits 1, 1, 2, 2, 2*pi, 2*pi, 2*pi rad/s and efforts 232, 232,
  100, 100, 14.5, 14.5, 14.5 N m (PA-10 servo class data).

  The MJCF model (librarian_robot.xml) uses the same numbers; tests/kinematics checks that
  forward kinematics from this file and MuJoCo agree to 1e-6 over random configurations.

  Frames after the flange (all fixed):
    ft_sensor        JR3-class six-axis sensor body, on the flange
    ft_frame         the sensor's measurement frame (its tool face), 30 mm above the flange
    gripper_base     parallel-jaw gripper palm
    tcp              tool centre point: between the fingers, at the right nail's tip
    camera           stereo head centre C, 90 mm baseline along x
    camera_left_optical / camera_right_optical
                     optical frames (x right, y down, z along the view), OpenCV convention
  The approach direction is the flange z axis; the cameras look along it.
-->
<robot name="pa10">
  <!-- the mobile base's frame on the floor (Nomad XR4000 class); the arm stands on its top -->
  <link name="base_link"/>
  <joint name="base_to_pa10" type="fixed">
    <parent link="base_link"/><child link="pa10_base"/>
    <origin xyz="0.12 0 0.6" rpy="0 0 0"/>
  </joint>

  <link name="pa10_base">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="5.0"/>
      <inertia ixx="0.0150" ixy="0" ixz="0" iyy="0.0150" iyz="0" izz="0.0203"/>
    </inertial>
    <visual><origin xyz="0 0 0.05" rpy="0 0 0"/><geometry><cylinder radius="0.09" length="0.1"/></geometry></visual>
    <collision><origin xyz="0 0 0.05" rpy="0 0 0"/><geometry><cylinder radius="0.09" length="0.1"/></geometry></collision>
  </link>

  <link name="link1">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="9.8"/>
      <inertia ixx="0.0933" ixy="0" ixz="0" iyy="0.0933" iyz="0" izz="0.0397"/>
    </inertial>
    <visual><origin xyz="0 0 0.1" rpy="0 0 0"/><geometry><cylinder radius="0.085" length="0.2"/></geometry></visual>
    <collision><origin xyz="0 0 0.1" rpy="0 0 0"/><geometry><cylinder radius="0.085" length="0.2"/></geometry></collision>
  </link>
  <joint name="S1" type="revolute">
    <parent link="pa10_base"/><child link="link1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.0892" upper="3.0892" velocity="1.0" effort="232"/>
  </joint>

  <link name="link2">
    <inertial>
      <origin xyz="0 0 0.12" rpy="0 0 0"/>
      <mass value="8.4"/>
      <inertia ixx="0.0992" ixy="0" ixz="0" iyy="0.0992" iyz="0" izz="0.0269"/>
    </inertial>
    <visual><origin xyz="0 0 0.1" rpy="0 0 0"/><geometry><cylinder radius="0.075" length="0.2"/></geometry></visual>
    <collision><origin xyz="0 0 0.1" rpy="0 0 0"/><geometry><cylinder radius="0.075" length="0.2"/></geometry></collision>
  </link>
  <joint name="S2" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="0 0 0.215" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.6406" upper="1.6406" velocity="1.0" effort="232"/>
  </joint>

  <link name="link3">
    <inertial>
      <origin xyz="0 0 0.125" rpy="0 0 0"/>
      <mass value="3.5"/>
      <inertia ixx="0.0225" ixy="0" ixz="0" iyy="0.0225" iyz="0" izz="0.00858"/>
    </inertial>
    <visual><origin xyz="0 0 0.125" rpy="0 0 0"/><geometry><cylinder radius="0.065" length="0.25"/></geometry></visual>
    <collision><origin xyz="0 0 0.125" rpy="0 0 0"/><geometry><cylinder radius="0.065" length="0.25"/></geometry></collision>
  </link>
  <joint name="S3" type="revolute">
    <parent link="link2"/><child link="link3"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.0369" upper="3.0369" velocity="2.0" effort="100"/>
  </joint>

  <link name="link4">
    <inertial>
      <origin xyz="0 0 0.12" rpy="0 0 0"/>
      <mass value="4.3"/>
      <inertia ixx="0.0368" ixy="0" ixz="0" iyy="0.0368" iyz="0" izz="0.00908"/>
    </inertial>
    <visual><origin xyz="0 0 0.125" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.25"/></geometry></visual>
    <collision><origin xyz="0 0 0.125" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.25"/></geometry></collision>
  </link>
  <joint name="E1" type="revolute">
    <parent link="link3"/><child link="link4"/>
    <origin xyz="0 0 0.25" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.3911" upper="2.3911" velocity="2.0" effort="100"/>
  </joint>

  <link name="link5">
    <inertial>
      <origin xyz="0 0 0.125" rpy="0 0 0"/>
      <mass value="3.5"/>
      <inertia ixx="0.0209" ixy="0" ixz="0" iyy="0.0209" iyz="0" izz="0.00529"/>
    </inertial>
    <visual><origin xyz="0 0 0.125" rpy="0 0 0"/><geometry><cylinder radius="0.055" length="0.25"/></geometry></visual>
    <collision><origin xyz="0 0 0.125" rpy="0 0 0"/><geometry><cylinder radius="0.055" length="0.25"/></geometry></collision>
  </link>
  <joint name="E2" type="revolute">
    <parent link="link4"/><child link="link5"/>
    <origin xyz="0 0 0.25" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-4.4506" upper="4.4506" velocity="6.2832" effort="14.5"/>
  </joint>

  <link name="link6">
    <inertial>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.00274" ixy="0" ixz="0" iyy="0.00274" iyz="0" izz="0.00188"/>
    </inertial>
    <visual><origin xyz="0 0 0.035" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.07"/></geometry></visual>
    <collision><origin xyz="0 0 0.035" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.07"/></geometry></collision>
  </link>
  <joint name="W1" type="revolute">
    <parent link="link5"/><child link="link6"/>
    <origin xyz="0 0 0.25" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.8798" upper="2.8798" velocity="6.2832" effort="14.5"/>
  </joint>

  <link name="link7">
    <inertial>
      <origin xyz="0 0 -0.005" rpy="0 0 0"/>
      <mass value="0.24"/>
      <inertia ixx="0.000114" ixy="0" ixz="0" iyy="0.000114" iyz="0" izz="0.000192"/>
    </inertial>
    <visual><origin xyz="0 0 -0.005" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.01"/></geometry></visual>
  </link>
  <joint name="W2" type="revolute">
    <parent link="link6"/><child link="link7"/>
    <origin xyz="0 0 0.08" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-4.4506" upper="4.4506" velocity="6.2832" effort="14.5"/>
  </joint>

  <!-- JR3-class wrist sensor: 30 mm thick, 0.3 kg -->
  <link name="ft_sensor">
    <inertial>
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.000200" ixy="0" ixz="0" iyy="0.000200" iyz="0" izz="0.000240"/>
    </inertial>
    <visual><origin xyz="0 0 0.015" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.03"/></geometry></visual>
  </link>
  <joint name="flange_to_ft_sensor" type="fixed">
    <parent link="link7"/><child link="ft_sensor"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <link name="ft_frame"/>
  <joint name="ft_sensor_to_ft_frame" type="fixed">
    <parent link="ft_sensor"/><child link="ft_frame"/>
    <origin xyz="0 0 0.03" rpy="0 0 0"/>
  </joint>

  <!-- parallel-jaw gripper; the finger joints are simulated in MJCF, they do not move the tcp -->
  <link name="gripper_base">
    <inertial>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.00150" ixy="0" ixz="0" iyy="0.00100" iyz="0" izz="0.00200"/>
    </inertial>
    <visual><origin xyz="0 0 0.025" rpy="0 0 0"/><geometry><box size="0.14 0.05 0.05"/></geometry></visual>
  </link>
  <joint name="ft_frame_to_gripper_base" type="fixed">
    <parent link="ft_frame"/><child link="gripper_base"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <link name="tcp"/>
  <joint name="gripper_base_to_tcp" type="fixed">
    <parent link="gripper_base"/><child link="tcp"/>
    <origin xyz="0 0 0.17" rpy="0 0 0"/>
  </joint>

  <!-- stereo head (Videre MEGA-D class) on the flange, above the gripper (-y is up in the image) -->
  <link name="camera"/>
  <joint name="flange_to_camera" type="fixed">
    <parent link="link7"/><child link="camera"/>
    <origin xyz="0 -0.1 0.06" rpy="0 0 0"/>
  </joint>
  <link name="camera_left_optical"/>
  <joint name="camera_to_left" type="fixed">
    <parent link="camera"/><child link="camera_left_optical"/>
    <origin xyz="-0.045 0 0" rpy="0 0 0"/>
  </joint>
  <link name="camera_right_optical"/>
  <joint name="camera_to_right" type="fixed">
    <parent link="camera"/><child link="camera_right_optical"/>
    <origin xyz="0.045 0 0" rpy="0 0 0"/>
  </joint>
</robot>
