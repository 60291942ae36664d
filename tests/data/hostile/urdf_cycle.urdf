<?xml version="1.0"?>
<robot name="urdf_cycle">
  <link name="a"><collision><geometry><box size="0.01 0.01 0.01"/></geometry></collision></link>
  <link name="b"><collision><geometry><box size="0.01 0.01 0.01"/></geometry></collision></link>
  <joint name="a_to_b" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="b_to_a" type="fixed"><parent link="b"/><child link="a"/></joint>
</robot>
