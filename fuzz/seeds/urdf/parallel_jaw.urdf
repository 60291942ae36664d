<?xml version="1.0"?>
<!--
  graspmc's bundled parallel-jaw gripper, written for this project (box geometry only, so it
  needs no mesh files). Dimensions after a generic two-finger industrial gripper.

  Frames (metres; every joint frame is parallel to the palm frame):
    palm           root; origin at the centre of the mounting face, +z towards the fingertips
                   (the approach axis), fingers close along ±y. Palm box 0.08 × 0.12 × 0.05,
                   z ∈ [0, 0.05].
    gripper_frame  fixed at (0, 0, 0.085) in palm: midway between the pads' centres, the frame a
                   grasp pose places. Same axes as palm.
    left_finger    prismatic along +y from (0, 0, 0.05); right_finger along −y, a mimic of it
                   (multiplier 1, offset 0). Joint value q = distance from the centre plane
                   y = 0 to each pad's contact face: opening between the pads = 2q.
                   q = 0.0425 fully open (0.085 between pads), q = 0 closed (pads touching).
    left_pad, right_pad  fixed on the fingers' inner faces, at the fingertips: 0.02 × 0.002 ×
                   0.03 boxes spanning z ∈ [0.07, 0.10] in palm, contact faces at y = ±q.
    Finger boxes 0.02 × 0.01 × 0.05, z ∈ [0.05, 0.10], behind the pads (|y| ∈ [q + 0.002, q + 0.012]).
-->
<robot name="graspmc_parallel_jaw">
  <link name="palm">
    <inertial>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="7.04e-4" ixy="0" ixz="0" iyy="3.71e-4" iyz="0" izz="8.67e-4"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><box size="0.08 0.12 0.05"/></geometry>
    </visual>
    <collision name="palm">
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><box size="0.08 0.12 0.05"/></geometry>
    </collision>
  </link>

  <link name="gripper_frame"/>
  <joint name="gripper_frame_joint" type="fixed">
    <parent link="palm"/>
    <child link="gripper_frame"/>
    <origin xyz="0 0 0.085" rpy="0 0 0"/>
  </joint>

  <link name="left_finger">
    <inertial>
      <origin xyz="0 0.007 0.025" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.083e-5" ixy="0" ixz="0" iyy="1.208e-5" iyz="0" izz="2.08e-6"/>
    </inertial>
    <visual>
      <origin xyz="0 0.007 0.025" rpy="0 0 0"/>
      <geometry><box size="0.02 0.01 0.05"/></geometry>
    </visual>
    <collision name="left_finger">
      <origin xyz="0 0.007 0.025" rpy="0 0 0"/>
      <geometry><box size="0.02 0.01 0.05"/></geometry>
    </collision>
  </link>
  <joint name="left_finger_joint" type="prismatic">
    <parent link="palm"/>
    <child link="left_finger"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.0425" effort="100" velocity="0.1"/>
  </joint>

  <link name="left_pad">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="3.77e-7" ixy="0" ixz="0" iyy="5.42e-7" iyz="0" izz="1.68e-7"/>
    </inertial>
    <visual>
      <geometry><box size="0.02 0.002 0.03"/></geometry>
    </visual>
    <collision name="left_pad">
      <geometry><box size="0.02 0.002 0.03"/></geometry>
    </collision>
  </link>
  <joint name="left_pad_joint" type="fixed">
    <parent link="left_finger"/>
    <child link="left_pad"/>
    <origin xyz="0 0.001 0.035" rpy="0 0 0"/>
  </joint>

  <link name="right_finger">
    <inertial>
      <origin xyz="0 -0.007 0.025" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.083e-5" ixy="0" ixz="0" iyy="1.208e-5" iyz="0" izz="2.08e-6"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.007 0.025" rpy="0 0 0"/>
      <geometry><box size="0.02 0.01 0.05"/></geometry>
    </visual>
    <collision name="right_finger">
      <origin xyz="0 -0.007 0.025" rpy="0 0 0"/>
      <geometry><box size="0.02 0.01 0.05"/></geometry>
    </collision>
  </link>
  <joint name="right_finger_joint" type="prismatic">
    <parent link="palm"/>
    <child link="right_finger"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.0425" effort="100" velocity="0.1"/>
    <mimic joint="left_finger_joint" multiplier="1" offset="0"/>
  </joint>

  <link name="right_pad">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="3.77e-7" ixy="0" ixz="0" iyy="5.42e-7" iyz="0" izz="1.68e-7"/>
    </inertial>
    <visual>
      <geometry><box size="0.02 0.002 0.03"/></geometry>
    </visual>
    <collision name="right_pad">
      <geometry><box size="0.02 0.002 0.03"/></geometry>
    </collision>
  </link>
  <joint name="right_pad_joint" type="fixed">
    <parent link="right_finger"/>
    <child link="right_pad"/>
    <origin xyz="0 -0.001 0.035" rpy="0 0 0"/>
  </joint>
</robot>
