<?xml version="1.0"?>
<!-- A synthetic 12-joint quadruped (ANYmal-like layout, not a real robot): HAA about x, HFE and KFE about y, the right legs' hip frames turned by pi about z, hind hips tilted, fixed feet and an IMU link, full inertia tensors. For tests and benchmarks. -->
<robot name="quadruped18">
  <link name="base"><inertial><origin xyz="-0.018 0.002 0.048" rpy="0 0 0"/><mass value="16.8"/><inertia ixx="0.268" ixy="0.0012" ixz="-0.0071" iyy="0.452" iyz="0.0009" izz="0.512"/></inertial></link>
  <link name="imu_link"/>
  <joint name="imu_joint" type="fixed"><parent link="base"/><child link="imu_link"/><origin xyz="0.04 -0.01 0.08" rpy="0 0.1 0"/></joint>
  <link name="LF_HIP"><inertial><origin xyz="0.0640 -0.0160 0.0004" rpy="0 0 0"/><mass value="2.78"/><inertia ixx="0.0027" ixy="0.000010" ixz="-0.00003" iyy="0.0031" iyz="0.000020" izz="0.0025"/></inertial></link>
  <joint name="LF_HAA" type="revolute"><parent link="base"/><child link="LF_HIP"/><origin xyz="0.277 0.116 0.0" rpy="0 0.0 0.000000000000000"/><axis xyz="1 0 0"/><limit lower="-0.72" upper="0.49" effort="80" velocity="7.5"/></joint>
  <link name="LF_THIGH"><inertial><origin xyz="0.0 0.018 -0.141" rpy="0 0 0"/><mass value="1.63"/><inertia ixx="0.0120" ixy="-0.00002" ixz="0.00011" iyy="0.0116" iyz="0.00068" izz="0.0019"/></inertial></link>
  <joint name="LF_HFE" type="revolute"><parent link="LF_HIP"/><child link="LF_THIGH"/><origin xyz="0.0635 0.041 0.0" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-9.42" upper="9.42" effort="80" velocity="7.5"/></joint>
  <link name="LF_SHANK"><inertial><origin xyz="0.031 -0.004 -0.122" rpy="0 0 0"/><mass value="0.54"/><inertia ixx="0.0032" ixy="0.0" ixz="-0.00022" iyy="0.0033" iyz="0.00001" izz="0.0003"/></inertial></link>
  <joint name="LF_KFE" type="revolute"><parent link="LF_THIGH"/><child link="LF_SHANK"/><origin xyz="0.0 0.109 -0.25" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-9.42" upper="9.42" effort="80" velocity="7.5"/></joint>
  <link name="LF_FOOT"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.05"/><inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.00001" iyz="0" izz="0.00001"/></inertial></link>
  <joint name="LF_FOOT_JOINT" type="fixed"><parent link="LF_SHANK"/><child link="LF_FOOT"/><origin xyz="0.1 -0.02 -0.3" rpy="0 0 0"/></joint>
  <link name="RF_HIP"><inertial><origin xyz="0.0640 0.0160 0.0004" rpy="0 0 0"/><mass value="2.78"/><inertia ixx="0.0027" ixy="-0.000010" ixz="-0.00003" iyy="0.0031" iyz="-0.000020" izz="0.0025"/></inertial></link>
  <joint name="RF_HAA" type="revolute"><parent link="base"/><child link="RF_HIP"/><origin xyz="0.277 -0.116 0.0" rpy="0 0.0 3.141592653589793"/><axis xyz="1 0 0"/><limit lower="-0.72" upper="0.49" effort="80" velocity="7.5"/></joint>
  <link name="RF_THIGH"><inertial><origin xyz="0.0 0.018 -0.141" rpy="0 0 0"/><mass value="1.63"/><inertia ixx="0.0120" ixy="-0.00002" ixz="0.00011" iyy="0.0116" iyz="0.00068" izz="0.0019"/></inertial></link>
  <joint name="RF_HFE" type="revolute"><parent link="RF_HIP"/><child link="RF_THIGH"/><origin xyz="0.0635 0.041 0.0" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-9.42" upper="9.42" effort="80" velocity="7.5"/></joint>
  <link name="RF_SHANK"><inertial><origin xyz="0.031 -0.004 -0.122" rpy="0 0 0"/><mass value="0.54"/><inertia ixx="0.0032" ixy="0.0" ixz="-0.00022" iyy="0.0033" iyz="0.00001" izz="0.0003"/></inertial></link>
  <joint name="RF_KFE" type="revolute"><parent link="RF_THIGH"/><child link="RF_SHANK"/><origin xyz="0.0 0.109 -0.25" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-9.42" upper="9.42" effort="80" velocity="7.5"/></joint>
  <link name="RF_FOOT"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.05"/><inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.00001" iyz="0" izz="0.00001"/></inertial></link>
  <joint name="RF_FOOT_JOINT" type="fixed"><parent link="RF_SHANK"/><child link="RF_FOOT"/><origin xyz="0.1 -0.02 -0.3" rpy="0 0 0"/></joint>
  <link name="LH_HIP"><inertial><origin xyz="-0.0640 -0.0160 0.0004" rpy="0 0 0"/><mass value="2.78"/><inertia ixx="0.0027" ixy="0.000010" ixz="-0.00003" iyy="0.0031" iyz="0.000020" izz="0.0025"/></inertial></link>
  <joint name="LH_HAA" type="revolute"><parent link="base"/><child link="LH_HIP"/><origin xyz="-0.277 0.116 0.0" rpy="0 0.05 0.000000000000000"/><axis xyz="1 0 0"/><limit lower="-0.72" upper="0.49" effort="80" velocity="7.5"/></joint>
  <link name="LH_THIGH"><inertial><origin xyz="0.0 0.018 -0.141" rpy="0 0 0"/><mass value="1.63"/><inertia ixx="0.0120" ixy="-0.00002" ixz="0.00011" iyy="0.0116" iyz="0.00068" izz="0.0019"/></inertial></link>
  <joint name="LH_HFE" type="revolute"><parent link="LH_HIP"/><child link="LH_THIGH"/><origin xyz="0.0635 0.041 0.0" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-9.42" upper="9.42" effort="80" velocity="7.5"/></joint>
  <link name="LH_SHANK"><inertial><origin xyz="0.031 -0.004 -0.122" rpy="0 0 0"/><mass value="0.54"/><inertia ixx="0.0032" ixy="0.0" ixz="-0.00022" iyy="0.0033" iyz="0.00001" izz="0.0003"/></inertial></link>
  <joint name="LH_KFE" type="revolute"><parent link="LH_THIGH"/><child link="LH_SHANK"/><origin xyz="0.0 0.109 -0.25" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-9.42" upper="9.42" effort="80" velocity="7.5"/></joint>
  <link name="LH_FOOT"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.05"/><inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.00001" iyz="0" izz="0.00001"/></inertial></link>
  <joint name="LH_FOOT_JOINT" type="fixed"><parent link="LH_SHANK"/><child link="LH_FOOT"/><origin xyz="0.1 -0.02 -0.3" rpy="0 0 0"/></joint>
  <link name="RH_HIP"><inertial><origin xyz="-0.0640 0.0160 0.0004" rpy="0 0 0"/><mass value="2.78"/><inertia ixx="0.0027" ixy="-0.000010" ixz="-0.00003" iyy="0.0031" iyz="-0.000020" izz="0.0025"/></inertial></link>
  <joint name="RH_HAA" type="revolute"><parent link="base"/><child link="RH_HIP"/><origin xyz="-0.277 -0.116 0.0" rpy="0 0.05 3.141592653589793"/><axis xyz="1 0 0"/><limit lower="-0.72" upper="0.49" effort="80" velocity="7.5"/></joint>
  <link name="RH_THIGH"><inertial><origin xyz="0.0 0.018 -0.141" rpy="0 0 0"/><mass value="1.63"/><inertia ixx="0.0120" ixy="-0.00002" ixz="0.00011" iyy="0.0116" iyz="0.00068" izz="0.0019"/></inertial></link>
  <joint name="RH_HFE" type="revolute"><parent link="RH_HIP"/><child link="RH_THIGH"/><origin xyz="0.0635 0.041 0.0" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-9.42" upper="9.42" effort="80" velocity="7.5"/></joint>
  <link name="RH_SHANK"><inertial><origin xyz="0.031 -0.004 -0.122" rpy="0 0 0"/><mass value="0.54"/><inertia ixx="0.0032" ixy="0.0" ixz="-0.00022" iyy="0.0033" iyz="0.00001" izz="0.0003"/></inertial></link>
  <joint name="RH_KFE" type="revolute"><parent link="RH_THIGH"/><child link="RH_SHANK"/><origin xyz="0.0 0.109 -0.25" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-9.42" upper="9.42" effort="80" velocity="7.5"/></joint>
  <link name="RH_FOOT"><inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0.05"/><inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.00001" iyz="0" izz="0.00001"/></inertial></link>
  <joint name="RH_FOOT_JOINT" type="fixed"><parent link="RH_SHANK"/><child link="RH_FOOT"/><origin xyz="0.1 -0.02 -0.3" rpy="0 0 0"/></joint>
</robot>
