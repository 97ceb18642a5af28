<?xml version="1.0"?>
<!--
  A 6-joint arm with the kinematics of the Universal Robots UR5e, written for ppfc from
  the manufacturer's published parameters (kinematics only: no meshes, no inertias, no
  collision geometry). Not UR's URDF: ppfc's own description.

  Source of the numbers: Universal Robots, "DH parameters for calculations of kinematics
  and dynamics" (UR5e) and the UR5e technical specifications: joint ranges +-360 deg,
  joint speeds 180 deg/s, joint torques 150 N m (base, shoulder, elbow) and 28 N m
  (wrists). Standard (distal) Denavit-Hartenberg table:

    joint   a [m]     d [m]    alpha [rad]
    1       0         0.1625   pi/2
    2      -0.425     0        0
    3      -0.3922    0        0
    4       0         0.1333   pi/2
    5       0         0.0997  -pi/2
    6       0         0.0996   0

  Standard convention: T_i = RotZ(theta_i) TransZ(d_i) TransX(a_i) RotX(alpha_i), so
  joint i turns about the z axis of frame i-1 and the fixed part of row i follows it:
  joint 1 has the identity origin, joint i > 1 the origin xyz = (a_{i-1}, 0, d_{i-1}),
  rpy = (alpha_{i-1}, 0, 0) (TransZ and TransX commute), and the flange (tool0) is a fixed
  joint with row 6's part. theta_i = q_i (UR's zero configuration: the arm stretched
  out along -x of the base).

  Joint acceleration limits are not published; ppfc's scenarios/ur5e_plane.json states
  the ones it uses (robot.acceleration_limits).
-->
<robot name="ppfc_ur5e">
  <link name="base_link"/>
  <link name="link_1"/>
  <link name="link_2"/>
  <link name="link_3"/>
  <link name="link_4"/>
  <link name="link_5"/>
  <link name="link_6"/>
  <link name="tool0"/>
  <joint name="shoulder_pan" type="revolute">
    <parent link="base_link"/>
    <child link="link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="150"/>
  </joint>
  <joint name="shoulder_lift" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0 0 0.1625" rpy="1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="150"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="150"/>
  </joint>
  <joint name="wrist_1" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="-0.3922 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="28"/>
  </joint>
  <joint name="wrist_2" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="0 0 0.1333" rpy="1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="28"/>
  </joint>
  <joint name="wrist_3" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="0 0 0.0997" rpy="-1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="28"/>
  </joint>
  <joint name="flange" type="fixed">
    <parent link="link_6"/>
    <child link="tool0"/>
    <origin xyz="0 0 0.0996" rpy="0 0 0"/>
  </joint>
</robot>
