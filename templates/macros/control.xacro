<?xml version="1.0"?>
<!-- The motors, for ROS and Drake (see robot.urdf.xacro for the data):
       <transmission>   one per actuator, SimpleTransmission on the actuated joint. Drake makes it a
                        JointActuator whose effort limit is the joint's <limit effort> (the motor's
                        stall torque); drake:controller_gains are the model's kp, kd (Drake's PD-
                        controlled actuators), drake:rotor_inertia and drake:gear_ratio its
                        reflected rotor inertia (rotor_inertia x gear_ratio^2 = the joint armature).
       <ros2_control>   one system on the actuated joints only (the loop's passive joints have no
                        motor): position and velocity command interfaces (min, max from the joint
                        and motor limits), position, velocity and effort state interfaces. The
                        hardware plugin is ros2_control's mock_components/GenericSystem, a
                        placeholder to swap for the robot's driver. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro" xmlns:drake="http://drake.mit.edu">
  <xacro:macro name="lf_transmission" params="t">
    <transmission name="${t.name}">
      <type>transmission_interface/SimpleTransmission</type>
      <joint name="${t.joint}">
        <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
      </joint>
      <actuator name="${t.actuator}">
        <mechanicalReduction>${t.reduction}</mechanicalReduction>
        <drake:controller_gains p="${t.p}" d="${t.d}"/>
        <xacro:if value="${'rotor_inertia' in t}">
          <drake:rotor_inertia value="${t.rotor_inertia}"/>
          <drake:gear_ratio value="${t.reduction}"/>
        </xacro:if>
      </actuator>
    </transmission>
  </xacro:macro>

  <xacro:macro name="lf_transmissions" params="items">
    <xacro:if value="${len(items) > 0}">
      <xacro:lf_transmission t="${items[0]}"/>
      <xacro:lf_transmissions items="${items[1:]}"/>
    </xacro:if>
  </xacro:macro>

  <xacro:macro name="lf_interface_limits" params="lim">
    <xacro:if value="${'min' in lim}"><param name="min">${lim.min}</param></xacro:if>
    <xacro:if value="${'max' in lim}"><param name="max">${lim.max}</param></xacro:if>
  </xacro:macro>

  <xacro:macro name="lf_control_joint" params="j">
    <joint name="${j.name}">
      <command_interface name="position"><xacro:lf_interface_limits lim="${j.position}"/></command_interface>
      <command_interface name="velocity"><xacro:lf_interface_limits lim="${j.velocity}"/></command_interface>
      <state_interface name="position"><param name="initial_value">${j.initial}</param></state_interface>
      <state_interface name="velocity"/>
      <state_interface name="effort"/>
    </joint>
  </xacro:macro>

  <xacro:macro name="lf_control_joints" params="items">
    <xacro:if value="${len(items) > 0}">
      <xacro:lf_control_joint j="${items[0]}"/>
      <xacro:lf_control_joints items="${items[1:]}"/>
    </xacro:if>
  </xacro:macro>

  <xacro:macro name="lf_ros2_control" params="c">
    <xacro:if value="${len(c.joints) > 0}">
      <ros2_control name="${c.name}" type="system">
        <hardware>
          <plugin>${c.plugin}</plugin>
        </hardware>
        <xacro:lf_control_joints items="${c.joints}"/>
      </ros2_control>
    </xacro:if>
  </xacro:macro>
</robot>
