<?xml version="1.0"?>
<!-- An arm with a parallel gripper and coupled joints: a finger that mirrors the other (a mimic
     with multiplier 1 on an opposite axis, as grippers are written), a revolute joint in another
     branch that follows the shoulder with a multiplier and an offset, and a wrist whose
     follower hangs below it. -->
<robot name="mimic_gripper">
  <link name="base"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="upper"/>
    <origin xyz="0 0 0.3" rpy="0 0 0.4"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="100" velocity="2"/>
  </joint>
  <link name="upper">
    <inertial>
      <origin xyz="0.02 0.01 0.15" rpy="0.1 -0.2 0.3"/>
      <mass value="3.5"/>
      <inertia ixx="0.05" ixy="0.002" ixz="-0.003" iyy="0.04" iyz="0.001" izz="0.03"/>
    </inertial>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="upper"/>
    <child link="fore"/>
    <origin xyz="0.05 0 0.3" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0.6 0.8"/>
    <dynamics damping="0.3" friction="0.1"/>
    <limit lower="-3" upper="3" effort="50" velocity="3"/>
  </joint>
  <link name="fore">
    <inertial>
      <origin xyz="0.1 0 0.02"/>
      <mass value="1.8"/>
      <inertia ixx="0.01" ixy="0" ixz="0.001" iyy="0.02" iyz="0" izz="0.015"/>
    </inertial>
  </link>
  <joint name="wrist" type="revolute">
    <parent link="fore"/>
    <child link="hand"/>
    <origin xyz="0.25 0 0" rpy="0 0.3 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" effort="50" velocity="3"/>
  </joint>
  <link name="hand">
    <inertial>
      <origin xyz="0.03 0 0"/>
      <mass value="0.7"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.003" iyz="0.0002" izz="0.0025"/>
    </inertial>
  </link>
  <joint name="finger_left" type="prismatic">
    <parent link="hand"/>
    <child link="left_finger"/>
    <origin xyz="0.08 0.02 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
  </joint>
  <link name="left_finger">
    <inertial>
      <origin xyz="0.02 0.005 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.00005" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="finger_right" type="prismatic">
    <parent link="hand"/>
    <child link="right_finger"/>
    <origin xyz="0.08 -0.02 0"/>
    <axis xyz="0 -1 0"/>
    <mimic joint="finger_left"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
  </joint>
  <link name="right_finger">
    <inertial>
      <origin xyz="0.02 -0.005 0"/>
      <mass value="0.12"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.00005" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="tool" type="revolute">
    <parent link="hand"/>
    <child link="tool_link"/>
    <origin xyz="0.05 0 0.04" rpy="0 1.5707963267948966 0"/>
    <axis xyz="0 0 1"/>
    <mimic joint="wrist" multiplier="-0.5" offset="0.2"/>
    <limit lower="-3" upper="3" effort="50" velocity="3"/>
  </joint>
  <link name="tool_link">
    <inertial>
      <origin xyz="0 0.01 0.02"/>
      <mass value="0.3"/>
      <inertia ixx="0.0008" ixy="0.0001" ixz="0" iyy="0.0006" iyz="0" izz="0.0004"/>
    </inertial>
  </link>
  <joint name="counterweight" type="revolute">
    <parent link="upper"/>
    <child link="weight"/>
    <origin xyz="-0.05 0 0.1"/>
    <axis xyz="0 1 0"/>
    <mimic joint="shoulder" multiplier="2" offset="-0.1"/>
    <limit lower="-3" upper="3" effort="50" velocity="3"/>
  </joint>
  <link name="weight">
    <inertial>
      <origin xyz="-0.1 0 0"/>
      <mass value="0.9"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/>
    </inertial>
  </link>
</robot>
