<?xml version="1.0"?>
<robot name="urdf_infinite_box">
  <link name="palm"><collision><geometry><box size="inf 0.01 0.01"/></geometry></collision></link>
</robot>
