<?xml version="1.0"?>
<!--
  HomeMate: a round mobile base with a mast and a pan-tilt Kinect v1 head.

  Frames follow REP 103/105: x forward, y left, z up; optical frames x right, y down, z forward.
  base_link sits at floor level under the centre of the base; every length is in metres.

  Heights above the floor at pan = tilt = 0:
    base top 0.30, pan_joint 1.12, tilt_joint 1.17, camera_link (Kinect body centre) 1.20.
  camera_depth_frame and camera_rgb_frame lie on the Kinect's front face, 3.5 cm ahead of
  camera_link; the RGB camera is 2.5 cm to the right of the depth (IR) camera (y = -0.025).

  Tilt sign: tilt_joint turns about -y, so a positive tilt raises the camera's view and a negative
  one lowers it, as the Kinect's own tilt motor reports it (libfreenect: positive is up). The
  limits give 60 degrees down (-1.0472) and 30 degrees up (+0.5236), which is what searching a
  table top from 1.2 m needs.
-->
<robot name="homemate">
  <material name="base_grey">
    <color rgba="0.35 0.35 0.38 1"/>
  </material>
  <material name="mast_silver">
    <color rgba="0.75 0.75 0.78 1"/>
  </material>
  <material name="kinect_black">
    <color rgba="0.08 0.08 0.08 1"/>
  </material>

  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <mass value="18.0"/>
      <!-- Solid cylinder r = 0.25, h = 0.3: ixx = m (3 r^2 + h^2) / 12, izz = m r^2 / 2. -->
      <inertia ixx="0.41625" ixy="0" ixz="0" iyy="0.41625" iyz="0" izz="0.5625"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.25" length="0.3"/>
      </geometry>
      <material name="base_grey"/>
    </visual>
    <!-- The footprint: the bench reads the base radius and height from this cylinder. -->
    <collision>
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.25" length="0.3"/>
      </geometry>
    </collision>
  </link>

  <link name="mast_link">
    <inertial>
      <origin xyz="0 0 0.41" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.06743" ixy="0" ixz="0" iyy="0.06743" iyz="0" izz="0.000375"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.41" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.025" length="0.82"/>
      </geometry>
      <material name="mast_silver"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.41" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.025" length="0.82"/>
      </geometry>
    </collision>
  </link>

  <joint name="mast_joint" type="fixed">
    <parent link="base_link"/>
    <child link="mast_link"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
  </joint>

  <!-- Pan unit on top of the mast. -->
  <link name="pan_link">
    <inertial>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.000153" ixy="0" ixz="0" iyy="0.000153" iyz="0" izz="0.00018"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry>
        <box size="0.06 0.06 0.05"/>
      </geometry>
      <material name="mast_silver"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry>
        <box size="0.06 0.06 0.05"/>
      </geometry>
    </collision>
  </link>

  <joint name="pan_joint" type="revolute">
    <parent link="mast_link"/>
    <child link="pan_link"/>
    <origin xyz="0 0 0.82" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- +-170 degrees. -->
    <limit lower="-2.96706" upper="2.96706" effort="5.0" velocity="1.5"/>
  </joint>

  <!-- Tilt bracket; its origin is the tilt axis. -->
  <link name="tilt_link">
    <inertial>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.000057" ixy="0" ixz="0" iyy="0.0000167" iyz="0" izz="0.0000667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <geometry>
        <box size="0.04 0.08 0.02"/>
      </geometry>
      <material name="mast_silver"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <geometry>
        <box size="0.04 0.08 0.02"/>
      </geometry>
    </collision>
  </link>

  <joint name="tilt_joint" type="revolute">
    <parent link="pan_link"/>
    <child link="tilt_link"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <!-- About -y: positive tilt looks up, negative looks down (see the note at the top). -->
    <axis xyz="0 -1 0"/>
    <!-- -60 (down) to +30 (up) degrees. -->
    <limit lower="-1.0472" upper="0.5236" effort="3.0" velocity="1.0"/>
  </joint>

  <!-- The Kinect v1 body: 7 cm deep, 28 cm wide, 4 cm tall. -->
  <link name="camera_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.56"/>
      <inertia ixx="0.00373" ixy="0" ixz="0" iyy="0.00030" iyz="0" izz="0.00389"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.07 0.28 0.04"/>
      </geometry>
      <material name="kinect_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.07 0.28 0.04"/>
      </geometry>
    </collision>
  </link>

  <joint name="camera_joint" type="fixed">
    <parent link="tilt_link"/>
    <child link="camera_link"/>
    <origin xyz="0 0 0.03" rpy="0 0 0"/>
  </joint>

  <!-- Depth (IR) camera on the front face. -->
  <link name="camera_depth_frame"/>

  <joint name="camera_depth_joint" type="fixed">
    <parent link="camera_link"/>
    <child link="camera_depth_frame"/>
    <origin xyz="0.035 0 0" rpy="0 0 0"/>
  </joint>

  <link name="camera_depth_optical_frame"/>

  <joint name="camera_depth_optical_joint" type="fixed">
    <parent link="camera_depth_frame"/>
    <child link="camera_depth_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.5707963267949 0 -1.5707963267949"/>
  </joint>

  <!-- RGB camera, 2.5 cm to the right of the depth camera. -->
  <link name="camera_rgb_frame"/>

  <joint name="camera_rgb_joint" type="fixed">
    <parent link="camera_link"/>
    <child link="camera_rgb_frame"/>
    <origin xyz="0.035 -0.025 0" rpy="0 0 0"/>
  </joint>

  <link name="camera_rgb_optical_frame"/>

  <joint name="camera_rgb_optical_joint" type="fixed">
    <parent link="camera_rgb_frame"/>
    <child link="camera_rgb_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.5707963267949 0 -1.5707963267949"/>
  </joint>
</robot>
