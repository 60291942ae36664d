<?xml version="1.0"?>
<robot name="urdf_mimic_cycle">
  <link name="palm"><collision><geometry><box size="0.01 0.01 0.01"/></geometry></collision></link>
  <link name="left"><collision><geometry><box size="0.01 0.01 0.01"/></geometry></collision></link>
  <link name="right"><collision><geometry><box size="0.01 0.01 0.01"/></geometry></collision></link>
  <joint name="left_joint" type="prismatic"><parent link="palm"/><child link="left"/><axis xyz="0 1 0"/><limit lower="0" upper="0.05" effort="1" velocity="1"/><mimic joint="right_joint"/></joint>
  <joint name="right_joint" type="prismatic"><parent link="palm"/><child link="right"/><axis xyz="0 -1 0"/><limit lower="0" upper="0.05" effort="1" velocity="1"/><mimic joint="left_joint"/></joint>
</robot>
