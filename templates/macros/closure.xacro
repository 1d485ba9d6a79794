<?xml version="1.0"?>
<!-- The loops, which a URDF tree cannot hold, in the two forms other consumers read
     (see robot.urdf.xacro for the data):
       ball:  Drake's <drake:ball_constraint>: point P on body A and point Q on body B coincide.
              Two per closure, on the cut joint's axis CLOSURE_SPAN apart (as the MJCF's two
              connects), which leaves exactly the rotation about that axis: a revolute.
       loop:  Isaac Sim's URDF importer <loop_joint>: link1 and link2 frames (xyz, rpy in each
              link) that coincide when the loop is closed. Written only into <robot>.isaac.urdf,
              because Drake's parser rejects a file holding <loop_joint>. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro" xmlns:drake="http://drake.mit.edu">
  <xacro:macro name="lf_ball_constraint" params="c">
    <drake:ball_constraint>
      <drake:ball_constraint_body_A name="${c.body_a}"/>
      <drake:ball_constraint_body_B name="${c.body_b}"/>
      <drake:ball_constraint_p_AP value="${c.p_ap}"/>
      <drake:ball_constraint_p_BQ value="${c.p_bq}"/>
    </drake:ball_constraint>
  </xacro:macro>

  <xacro:macro name="lf_loop_joint" params="l">
    <loop_joint name="${l.name}" type="${l.type}">
      <link1 link="${l.link1.link}" xyz="${l.link1.xyz}" rpy="${l.link1.rpy}"/>
      <link2 link="${l.link2.link}" xyz="${l.link2.xyz}" rpy="${l.link2.rpy}"/>
    </loop_joint>
  </xacro:macro>

  <xacro:macro name="lf_ball_constraints" params="items">
    <xacro:if value="${len(items) > 0}">
      <xacro:lf_ball_constraint c="${items[0]}"/>
      <xacro:lf_ball_constraints items="${items[1:]}"/>
    </xacro:if>
  </xacro:macro>

  <xacro:macro name="lf_loop_joints" params="items">
    <xacro:if value="${len(items) > 0}">
      <xacro:lf_loop_joint l="${items[0]}"/>
      <xacro:lf_loop_joints items="${items[1:]}"/>
    </xacro:if>
  </xacro:macro>
</robot>
