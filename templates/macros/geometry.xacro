<?xml version="1.0"?>
<!-- Geometry, visual and collision elements for one linkforge geom (see robot.urdf.xacro). -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="lf_geometry" params="g">
    <geometry>
      <xacro:if value="${g.type == 'box'}"><box size="${g.size}"/></xacro:if>
      <xacro:if value="${g.type == 'cylinder'}"><cylinder radius="${g.radius}" length="${g.length}"/></xacro:if>
      <xacro:if value="${g.type == 'sphere'}"><sphere radius="${g.radius}"/></xacro:if>
      <xacro:if value="${g.type == 'mesh'}"><mesh filename="${g.filename}" scale="${g.scale}"/></xacro:if>
    </geometry>
  </xacro:macro>

  <xacro:macro name="lf_visual" params="g">
    <visual name="${g.name}">
      <origin xyz="${g.xyz}" rpy="${g.rpy}"/>
      <xacro:lf_geometry g="${g}"/>
      <xacro:if value="${'material' in g}"><material name="${g.material}"/></xacro:if>
    </visual>
  </xacro:macro>

  <xacro:macro name="lf_collision" params="g">
    <collision name="${g.name}">
      <origin xyz="${g.xyz}" rpy="${g.rpy}"/>
      <xacro:lf_geometry g="${g}"/>
    </collision>
  </xacro:macro>

  <xacro:macro name="lf_visuals" params="items">
    <xacro:if value="${len(items) > 0}">
      <xacro:lf_visual g="${items[0]}"/>
      <xacro:lf_visuals items="${items[1:]}"/>
    </xacro:if>
  </xacro:macro>

  <xacro:macro name="lf_collisions" params="items">
    <xacro:if value="${len(items) > 0}">
      <xacro:lf_collision g="${items[0]}"/>
      <xacro:lf_collisions items="${items[1:]}"/>
    </xacro:if>
  </xacro:macro>
</robot>
