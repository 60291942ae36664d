<?xml version="1.0"?>
<robot name="truncated">
  <link name="palm"><collision><geometry><box size="0.01 0.01 0.01"/></geometry></collision></link>
  <link name="finger"><collision><geometry><box size="0.01 0.
