<?xml version="1.0"?>
<!-- A 6R arm with generic origins (roll-pitch-yaw angles) and axes, from benches/scripts/generic_urdf_pair.py 3: its dynamics are generated in its axis frames (src/model/axis_frames.rs). -->
<robot name="gen6">
<link name="l0"/>
<joint name="j1" type="revolute"><parent link="l0"/><child link="l1"/><origin xyz="-0.249 -0.158 0.181" rpy="0.197 -0.974 -0.16"/><axis xyz="-0.04833329557296092 -0.82166602474033568 0.56791622298229072"/><limit lower="-3" upper="3" effort="10" velocity="2"/></joint>
<link name="l1"><inertial><origin xyz="-0.022 0.003 -0.014"/><mass value="0.9"/><inertia ixx="0.0518" ixy="-0.0005" ixz="-0.0" iyy="0.0563" iyz="0.0023" izz="0.0836"/></inertial></link>
<joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.051 -0.017 0.164" rpy="-1.127 0.497 -0.302"/><axis xyz="-0.66633642110884472 0.26003372531076868 0.69884063677269093"/><limit lower="-3" upper="3" effort="10" velocity="2"/></joint>
<link name="l2"><inertial><origin xyz="0.026 -0.04 0.048"/><mass value="1.23"/><inertia ixx="0.0659" ixy="0.0009" ixz="-0.0006" iyy="0.0373" iyz="0.0058" izz="0.0681"/></inertial></link>
<joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="-0.012 -0.212 0.119" rpy="-0.499 0.891 -0.539"/><axis xyz="0.36633750652359814 -0.61056251087266367 0.70214688750356313"/><limit lower="-3" upper="3" effort="10" velocity="2"/></joint>
<link name="l3"><inertial><origin xyz="-0.064 0.049 0.05"/><mass value="1.19"/><inertia ixx="0.0596" ixy="-0.0017" ixz="0.006" iyy="0.077" iyz="0.0061" izz="0.0252"/></inertial></link>
<joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/><origin xyz="-0.078 -0.249 -0.184" rpy="-0.687 0.861 -0.896"/><axis xyz="-0.50536471722628051 -0.012325968712836111 0.86281780989852774"/><limit lower="-3" upper="3" effort="10" velocity="2"/></joint>
<link name="l4"><inertial><origin xyz="0.042 -0.057 0.009"/><mass value="3.88"/><inertia ixx="0.0603" ixy="0.0021" ixz="-0.0011" iyy="0.0235" iyz="0.0004" izz="0.0548"/></inertial></link>
<joint name="j5" type="revolute"><parent link="l4"/><child link="l5"/><origin xyz="-0.012 0.022 0.164" rpy="-0.255 -1.153 0.067"/><axis xyz="-0.74516573539144126 0.60623653048795223 -0.27785840980697812"/><limit lower="-3" upper="3" effort="10" velocity="2"/></joint>
<link name="l5"><inertial><origin xyz="0.082 -0.021 -0.03"/><mass value="1.83"/><inertia ixx="0.0416" ixy="0.0053" ixz="0.0025" iyy="0.056" iyz="0.0052" izz="0.0307"/></inertial></link>
<joint name="j6" type="revolute"><parent link="l5"/><child link="l6"/><origin xyz="-0.148 -0.011 -0.094" rpy="-0.572 0.172 -0.437"/><axis xyz="0.2853707211085213 0.19024714740568088 -0.93934529031554936"/><limit lower="-3" upper="3" effort="10" velocity="2"/></joint>
<link name="l6"><inertial><origin xyz="-0.022 0.041 -0.082"/><mass value="2.05"/><inertia ixx="0.0328" ixy="0.0021" ixz="-0.0042" iyy="0.0467" iyz="-0.0041" izz="0.0399"/></inertial></link>
</robot>