<?xml version="1.0"?>
<robot name="two_jaw">
  <link name="base">
    <collision><origin xyz="0 0 0.01" rpy="0 0 0"/><geometry><cylinder radius="0.03" length="0.02"/></geometry></collision>
  </link>
  <link name="frame"/>
  <joint name="frame_joint" type="fixed">
    <parent link="base"/><child link="frame"/><origin xyz="0 0 0.08" rpy="0 0 0"/>
  </joint>
  <link name="left"><collision><origin xyz="0 0.01 0.03"/><geometry><capsule radius="0.005" length="0.04"/></geometry></collision></link>
  <link name="right"><collision><origin xyz="0 -0.01 0.03"/><geometry><sphere radius="0.008"/></geometry></collision></link>
  <joint name="left_joint" type="revolute">
    <parent link="base"/><child link="left"/><origin xyz="0 0.02 0.02" rpy="0 0 1.5708"/>
    <axis xyz="1 0 0"/><limit lower="-0.5" upper="0.5" effort="1" velocity="1"/>
  </joint>
  <joint name="right_joint" type="revolute">
    <parent link="base"/><child link="right"/><origin xyz="0 -0.02 0.02"/>
    <axis xyz="-1 0 0"/><limit lower="-0.5" upper="0.5" effort="1" velocity="1"/>
    <mimic joint="left_joint" multiplier="1" offset="0"/>
  </joint>
</robot>
