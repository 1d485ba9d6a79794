<?xml version="1.0"?>
<!-- One link: optional inertial (a massless frame link has none), visuals, collisions. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="lf_link" params="link">
    <link name="${link.name}">
      <xacro:if value="${'inertial' in link}"><xacro:lf_inertial i="${link.inertial}"/></xacro:if>
      <xacro:lf_visuals items="${link.visuals}"/>
      <xacro:lf_collisions items="${link.collisions}"/>
    </link>
  </xacro:macro>
</robot>
