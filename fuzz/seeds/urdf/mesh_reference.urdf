<robot name="meshed">
  <link name="palm"><collision><geometry><mesh filename="package://hand/meshes/palm.stl" scale="0.001 0.001 0.001"/></geometry></collision></link>
  <link name="finger"><collision><geometry><mesh filename="finger.dae"/></geometry></collision></link>
  <joint name="finger_joint" type="prismatic">
    <parent link="palm"/><child link="finger"/><axis xyz="0 1 0"/><limit lower="0" upper="0.04" effort="1" velocity="1"/>
  </joint>
</robot>
