<?xml version="1.0"?>
<robot name="urdf_garbage_mesh">
  <link name="palm"><collision><geometry><box size="0.01 0.01 0.01"/></geometry></collision></link>
  <link name="finger"><collision><geometry><mesh filename="garbage.stl"/></geometry></collision></link>
  <joint name="slide" type="prismatic"><parent link="palm"/><child link="finger"/><axis xyz="0 1 0"/><limit lower="0" upper="0.05" effort="1" velocity="1"/></joint>
</robot>
