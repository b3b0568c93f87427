<?xml version="1.0"?>
<!-- graspd's test object in PyBullet's layout: a T of two boxes (shaft 3 × 3 × 20 cm, head
     10 × 4 × 4 cm across its top), a visual mesh, and a collision mesh of two convex parts. -->
<robot name="tee">
  <link name="base_link">
    <contact>
      <lateral_friction value="0.8"/>
    </contact>
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0.02"/>
      <mass value="0.39"/>
      <inertia ixx="0.0012" ixy="0" ixz="0" iyy="0.0013" iyz="0" izz="0.0001"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="tee_visual.obj" scale="1 1 1"/>
      </geometry>
    </visual>
    <collision>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry>
        <mesh filename="tee_collision.obj" scale="1 1 1"/>
      </geometry>
    </collision>
  </link>
</robot>
