<?xml version="1.0"?>
<!-- linkforge: the spanning tree of a robot model as URDF.

     Rendered by linkforge/export/urdf.py with the xacro Python package (no ROS needed):
       xacro.process_file("templates/robot.urdf.xacro", mappings={"name": ..., "model": "tree.yaml"})
     `model` is a YAML (JSON) document written from linkforge.model.RobotModel:
       links:  [{name, inertial?, visuals: [geom], collisions: [geom]}]
       joints: [{name, type, parent, child, xyz, rpy, axis?, limit?, dynamics?}]
       materials: [{name, rgba}]
       transmissions: [{name, joint, actuator, reduction, p, d, rotor_inertia?}]
       ros2_control: {name, plugin, joints: [{name, position: {min?, max?}, velocity: {min?, max?}, initial}]}
       ball_constraints: [{body_a, body_b, p_ap, p_bq}]          (Drake)
       loop_joints: [{name, type, link1: {link, xyz, rpy}, link2}]   (Isaac Sim; only in <robot>.isaac.urdf)
     where every pose is a pre-formatted "x y z" / "r p y" string and geom is
     {name?, xyz, rpy, material?, type: box|cylinder|sphere|mesh, size|radius|length|filename|scale}.
     URDF itself has no loops: check_urdf, yourdfpy and PyBullet read the tree and ignore the
     transmission, ros2_control and drake: elements; the closures are also in <robot>.closures.json
     and <robot>.urdfplus.urdf. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro" xmlns:drake="http://drake.mit.edu" name="$(arg name)">
  <xacro:arg name="name" default="linkforge_robot"/>
  <xacro:arg name="model" default="tree.yaml"/>

  <xacro:include filename="macros/geometry.xacro"/>
  <xacro:include filename="macros/inertial.xacro"/>
  <xacro:include filename="macros/link.xacro"/>
  <xacro:include filename="macros/joint.xacro"/>
  <xacro:include filename="macros/control.xacro"/>
  <xacro:include filename="macros/closure.xacro"/>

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
  <xacro:lf_transmissions items="${tree.transmissions}"/>
  <xacro:lf_ros2_control c="${tree.ros2_control}"/>
  <xacro:lf_ball_constraints items="${tree.ball_constraints}"/>
  <xacro:lf_loop_joints items="${tree.loop_joints}"/>
</robot>
