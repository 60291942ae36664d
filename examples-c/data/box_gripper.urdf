<?xml version="1.0"?>
<!-- A parallel-jaw gripper of boxes for the examples (a copy of ffi-tests/data/box_gripper.urdf):
     a 2 cm palm, two 2 x 1 x 5 cm fingers whose inner faces sit at y = +-(joint value), 0.05 open
     to 0 closed; the TCP 4.5 cm above the palm. -->
<robot name="box_gripper">
  <link name="palm"><collision><geometry><box size="0.1 0.12 0.02"/></geometry></collision></link>
  <link name="tcp"/>
  <link name="left"><collision><origin xyz="0 0.005 0"/><geometry><box size="0.02 0.01 0.05"/></geometry></collision></link>
  <link name="right"><collision><origin xyz="0 0.005 0"/><geometry><box size="0.02 0.01 0.05"/></geometry></collision></link>
  <joint name="tcp_joint" type="fixed"><parent link="palm"/><child link="tcp"/><origin xyz="0 0 0.045"/></joint>
  <joint name="left_joint" type="prismatic"><parent link="palm"/><child link="left"/>
    <origin xyz="0 0 0.045"/><axis xyz="0 1 0"/><limit lower="0" upper="0.05" effort="1" velocity="1"/></joint>
  <joint name="right_joint" type="prismatic"><parent link="palm"/><child link="right"/>
    <origin xyz="0 0 0.045" rpy="0 0 3.141592653589793"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.05" effort="1" velocity="1"/><mimic joint="left_joint"/></joint>
</robot>
