<?xml version="1.0"?>
<!-- Mass properties: the inertial frame sits at the centre of mass with its axes along the
     principal axes (rpy), so the tensor is diagonal; PyBullet and Bullet read it as given. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="lf_inertial" params="i">
    <inertial>
      <origin xyz="${i.xyz}" rpy="${i.rpy}"/>
      <mass value="${i.mass}"/>
      <inertia ixx="${i.ixx}" ixy="${i.ixy}" ixz="${i.ixz}" iyy="${i.iyy}" iyz="${i.iyz}" izz="${i.izz}"/>
    </inertial>
  </xacro:macro>
</robot>
