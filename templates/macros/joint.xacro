<?xml version="1.0"?>
<!-- One tree joint. origin = the child link frame in the parent frame at q = 0; axis in the child
     frame. limit is required by URDF for revolute joints (effort in N m, velocity in rad/s). -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="lf_joint" params="joint">
    <joint name="${joint.name}" type="${joint.type}">
      <parent link="${joint.parent}"/>
      <child link="${joint.child}"/>
      <origin xyz="${joint.xyz}" rpy="${joint.rpy}"/>
      <xacro:if value="${'axis' in joint}"><axis xyz="${joint.axis}"/></xacro:if>
      <xacro:if value="${'limit' in joint and 'lower' in joint.limit}">
        <limit lower="${joint.limit.lower}" upper="${joint.limit.upper}"
               effort="${joint.limit.effort}" velocity="${joint.limit.velocity}"/>
      </xacro:if>
      <xacro:if value="${'limit' in joint and 'lower' not in joint.limit}">
        <limit effort="${joint.limit.effort}" velocity="${joint.limit.velocity}"/>
      </xacro:if>
      <xacro:if value="${'dynamics' in joint}">
        <dynamics damping="${joint.dynamics.damping}" friction="${joint.dynamics.friction}"/>
      </xacro:if>
    </joint>
  </xacro:macro>
</robot>
