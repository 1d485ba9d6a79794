<?xml version="1.0"?>
<!-- linkforge: the spanning tree of a robot model as URDF.

     Rendered by linkforge/export/urdf.py with the xacro Python package (no ROS needed):
       xacro.process_file("templates/robot.urdf.xacro", mappings={"name": ..., "model": "tree.yaml"})
     `model` is a YAML (JSON) document written from linkforge.model.RobotModel:
       links:  [{name, inertial?, visuals: [geom], collisions: [geom]}]
       joints: [{name, type, parent, child, xyz, rpy, axis?, limit?, dynamics?}]
       materials: [{name, rgba}]
     where every pose is a pre-formatted "x y z" / "r p y" string and geom is
     {name?, xyz, rpy, material?, type: box|cylinder|sphere|mesh, size|radius|length|filename|scale}.
     Loop closures are not part of URDF: see <robot>.closures.json and <robot>.urdfplus.urdf. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro" name="$(arg name)">
  <xacro:arg name="name" default="linkforge_robot"/>
  <xacro:arg name="model" default="tree.yaml"/>

  <xacro:include filename="macros/geometry.xacro"/>
  <xacro:include filename="macros/inertial.xacro"/>
  <xacro:include filename="macros/link.xacro"/>
  <xacro:include filename="macros/joint.xacro"/>

  <xacro:property name="tree" value="${xacro.load_yaml('$(arg model)')}"/>

  <!-- xacro has no loop statement: each list macro emits its head and recurses on the tail. -->
  <xacro:macro name="lf_materials" params="items">
    <xacro:if value="${len(items) > 0}">
      <material name="${items[0].name}"><color rgba="${items[0].rgba}"/></material>
      <xacro:lf_materials items="${items[1:]}"/>
    </xacro:if>
  </xacro:macro>

  <xacro:macro name="lf_links" params="items">
    <xacro:if value="${len(items) > 0}">
      <xacro:lf_link link="${items[0]}"/>
      <xacro:lf_links items="${items[1:]}"/>
    </xacro:if>
  </xacro:macro>

  <xacro:macro name="lf_joints" params="items">
    <xacro:if value="${len(items) > 0}">
      <xacro:lf_joint joint="${items[0]}"/>
      <xacro:lf_joints items="${items[1:]}"/>
    </xacro:if>
  </xacro:macro>

  <xacro:lf_materials items="${tree.materials}"/>
  <xacro:lf_links items="${tree.links}"/>
  <xacro:lf_joints items="${tree.joints}"/>
</robot>
