<?xml version="1.0"?>
<robot name="urdf_unknown_link">
  <link name="palm"><collision><geometry><box size="0.01 0.01 0.01"/></geometry></collision></link>
  <joint name="slide" type="prismatic"><parent link="palm"/><child link="ghost"/><axis xyz="0 1 0"/><limit lower="0" upper="0.05" effort="1" velocity="1"/></joint>
</robot>
