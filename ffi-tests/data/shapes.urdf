<?xml version="1.0"?>
<!-- One link per collision shape kind, for the geometry accessors' C tests: a cylinder turned
     a quarter about x, a sphere, a capsule and a tetrahedron mesh scaled by 2 (tetrahedron.obj). -->
<robot name="shapes">
  <link name="base">
    <collision><origin xyz="0.1 0 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.01" length="0.04"/></geometry></collision>
    <collision><origin xyz="0 0.2 0"/><geometry><sphere radius="0.03"/></geometry></collision>
  </link>
  <link name="tip">
    <collision><geometry><capsule radius="0.005" length="0.02"/></geometry></collision>
    <collision><origin xyz="0 0 0.3"/><geometry><mesh filename="tetrahedron.obj" scale="2 2 2"/></geometry></collision>
  </link>
  <joint name="hinge" type="revolute"><parent link="base"/><child link="tip"/>
    <origin xyz="0 0 0.5"/><axis xyz="0 0 2"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
