<?xml version="1.0"?>
<!-- A tree with what real URDFs have: tilted and unnormalised axes, generic roll-pitch-yaw
     angles, a prismatic and a continuous joint, a rotated inertial frame, a massive link fixed
     in the middle of a branch, a massless link, siblings written out of name order, and
     elements a dynamics reader skips. -->
<robot name="tilted_tree">
  <link name="base"/>
  <joint name="z_torso" type="revolute">
    <parent link="base"/>
    <child link="torso"/>
    <origin xyz="0.01 -0.02 0.3" rpy="0 0 0.25"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="100" velocity="2"/>
  </joint>
  <link name="torso">
    <inertial>
      <origin xyz="0.02 0.01 0.15" rpy="0.1 -0.2 0.3"/>
      <mass value="5.5"/>
      <inertia ixx="0.11" ixy="0.004" ixz="-0.003" iyy="0.09" iyz="0.002" izz="0.07"/>
    </inertial>
    <visual><geometry><mesh filename="package://torso.dae"/></geometry></visual>
  </link>
  <!-- the right branch is written before the left: the left comes first in q -->
  <joint name="right_shoulder" type="revolute">
    <parent link="torso"/>
    <child link="right_upper"/>
    <origin xyz="0 -0.2 0.35" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0.6 0.8"/>
    <dynamics damping="0.5" friction="0.2"/>
    <limit lower="-2" upper="2" effort="40" velocity="3"/>
  </joint>
  <link name="right_upper">
    <inertial>
      <origin xyz="0 0 0.12"/>
      <mass value="1.7"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.021" iyz="0" izz="0.004"/>
    </inertial>
  </link>
  <joint name="right_slide" type="prismatic">
    <parent link="right_upper"/>
    <child link="right_lower"/>
    <origin xyz="0.03 0 0.25" rpy="0.3 -0.7 1.1"/>
    <axis xyz="1 1 0"/>
    <limit lower="0" upper="0.2" effort="50" velocity="0.5"/>
  </joint>
  <link name="right_lower">
    <inertial>
      <origin xyz="0.05 0.01 -0.02" rpy="0 1.5707963267948966 0"/>
      <mass value="0.9"/>
      <inertia ixx="0.003" ixy="0.0001" ixz="0" iyy="0.004" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <joint name="left_shoulder" type="revolute">
    <parent link="torso"/>
    <child link="left_upper"/>
    <origin xyz="0 0.2 0.35" rpy="-1.5707963267948966 0 3.141592653589793"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-2" upper="2" effort="40" velocity="3"/>
  </joint>
  <link name="left_upper">
    <inertial>
      <origin xyz="0.01 0 0.11"/>
      <mass value="1.6"/>
      <inertia ixx="0.019" ixy="0" ixz="0.001" iyy="0.02" iyz="0" izz="0.0035"/>
    </inertial>
  </link>
  <joint name="left_bracket" type="fixed">
    <parent link="left_upper"/>
    <child link="left_motor"/>
    <origin xyz="0 0.03 0.22" rpy="0.4 0 -0.5"/>
  </joint>
  <link name="left_motor">
    <inertial>
      <origin xyz="0 0 0.01" rpy="0 0.2 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.0008" ixy="0" ixz="0" iyy="0.0008" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
  <joint name="left_wrist" type="continuous">
    <parent link="left_motor"/>
    <child link="left_hand"/>
    <origin xyz="0 0 0.05" rpy="0 -1.5707963267948966 0"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <link name="left_hand">
    <inertial>
      <origin xyz="0.02 0 0.03"/>
      <mass value="0.4"/>
      <inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0002"/>
    </inertial>
  </link>
  <joint name="left_tool" type="fixed">
    <parent link="left_hand"/>
    <child link="left_tool_tip"/>
    <origin xyz="0 0 0.08"/>
  </joint>
  <link name="left_tool_tip"/>
  <joint name="head" type="revolute">
    <parent link="torso"/>
    <child link="head_link"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <axis xyz="0 0 -2"/>
    <limit lower="-2" upper="2" effort="40" velocity="3"/>
  </joint>
  <link name="head_link">
    <inertial>
      <origin xyz="0 0.01 0.08"/>
      <mass value="1.1"/>
      <inertia ixx="0.006" ixy="0" ixz="0" iyy="0.006" iyz="0" izz="0.004"/>
    </inertial>
  </link>
  <transmission name="t1"><type>transmission_interface/SimpleTransmission</type></transmission>
  <gazebo reference="torso"><material>Gazebo/Grey</material></gazebo>
</robot>
