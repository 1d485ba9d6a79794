<mujoco model="bennett_a45_cut_chain">
  <compiler angle="radian" meshdir="assets" autolimits="true" />
  <!-- Euler, not implicitfast: MuJoCo's implicit integrators let the loop-closure equalities drift (a driven sweep at dt 0.005 s: worst closure 1.1e-3 m implicitfast, 1.5e-4 m Euler). -->
  <option timestep="0.005" integrator="Euler" />
  <size nuser_actuator="2" />
  <default>
    <default class="linkforge">
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0" rgba="0.75 0.75 0.78 1" />
      </default>
      <default class="collision">
        <geom group="3" density="0" rgba="0.4 0.5 0.8 0.4" />
      </default>
      <default class="foot">
        <geom group="3" density="0" condim="3" rgba="0.1 0.1 0.1 1" />
        <site group="5" rgba="0.9 0.1 0.1 1" />
      </default>
      <default class="closure">
        <site group="4" rgba="1 0.3 0.3 1" />
      </default>
    </default>
  </default>
  <asset>
    <mesh name="base_visual0" file="base_visual0.stl" inertia="exact" />
    <mesh name="base_visual1" file="base_visual1.stl" inertia="exact" />
    <mesh name="base_visual2" file="base_visual2.stl" inertia="exact" />
    <mesh name="base_visual3" file="base_visual3.stl" inertia="exact" />
    <mesh name="base_visual4" file="base_visual4.stl" inertia="exact" />
    <mesh name="base_visual5" file="base_visual5.stl" inertia="exact" />
    <mesh name="hip_visual0" file="hip_visual0.stl" inertia="exact" />
    <mesh name="hip_visual0_mirror" file="hip_visual0_mirror.stl" inertia="exact" />
    <mesh name="hip_visual1" file="hip_visual1.stl" inertia="exact" />
    <mesh name="hip_visual1_mirror" file="hip_visual1_mirror.stl" inertia="exact" />
    <mesh name="link1_visual0" file="link1_visual0.stl" inertia="exact" />
    <mesh name="link1_visual0_mirror" file="link1_visual0_mirror.stl" inertia="exact" />
    <mesh name="link2_visual0" file="link2_visual0.stl" inertia="exact" />
    <mesh name="link2_visual0_mirror" file="link2_visual0_mirror.stl" inertia="exact" />
  </asset>
  <worldbody>
    <body name="base" pos="0 0 0.203314990615" childclass="linkforge">
      <freejoint name="root" />
      <inertial pos="-5.49833114414e-18 0 -0.00248954895998" mass="1.262" fullinertia="0.00396403361005 0.0111761839226 0.0146814338142 0 9.48676900925e-20 -2.71050543121e-20" />
      <geom name="base_visual0" type="mesh" class="visual" mesh="base_visual0" />
      <geom name="base_visual1" type="mesh" class="visual" mesh="base_visual1" />
      <geom name="base_visual2" type="mesh" class="visual" mesh="base_visual2" />
      <geom name="base_visual3" type="mesh" class="visual" mesh="base_visual3" />
      <geom name="base_visual4" type="mesh" class="visual" mesh="base_visual4" />
      <geom name="base_visual5" type="mesh" class="visual" mesh="base_visual5" />
      <geom name="base_collision0" type="box" class="collision" size="0.129 0.07725 0.03" contype="32" conaffinity="31" friction="1 0.005 0.0001" />
      <body name="FL_hip" pos="0.15 0.06 0" quat="0.916402085717 0.400258937805 0 0">
        <joint name="FL_hip" type="hinge" axis="1 0 0" range="-0.6 0.6" limited="true" damping="0.02" armature="0.005" />
        <inertial pos="5.94040987394e-20 0.0301731128979 0.000115395880558" mass="0.478" fullinertia="0.000140227392636 0.000210656768761 0.000180578214258 1.08504883727e-21 1.16453776298e-22 2.00320852651e-07" />
        <geom name="FL_hip_visual0" type="mesh" class="visual" mesh="hip_visual0" />
        <geom name="FL_hip_visual1" type="mesh" class="visual" mesh="hip_visual1" />
        <geom name="FL_hip_collision0" type="box" class="collision" size="0.0179730598007 0.0180090065257 0.0370646046607" pos="0.000938523383346 0.0160570421231 0.000474397747637" quat="0.655338758697 -0.671347180957 0.237207733209 0.252104274609" contype="2" conaffinity="61" friction="1 0.005 0.0001" />
        <geom name="FL_hip_collision1" type="box" class="collision" size="0.0285 0.017 0.02325" pos="0 0.03055 0" contype="2" conaffinity="61" friction="1 0.005 0.0001" />
        <body name="FL_link1" pos="0 0.0728 6.0240729252e-18" quat="0.37546000163 -0.37546000163 0.599190943837 0.599190943837">
          <joint name="FL_thigh" type="hinge" axis="0 0 1" range="-1.92793432498 2.46855006079" limited="true" damping="0.02" armature="0.005" />
          <inertial pos="0.0698528025421 -0.00221627172662 0.00631517154277" mass="0.037611523" fullinertia="1.86581343585e-06 9.93152801606e-05 9.93101017986e-05 3.50715537076e-06 4.36535462492e-06 -1.01274198493e-07" />
          <geom name="FL_link1_visual0" type="mesh" class="visual" mesh="link1_visual0" />
          <geom name="FL_link1_collision0" type="capsule" class="collision" size="0.008 0.0670361237768" pos="0.067 -0.00203293199591 0.00490793199591" quat="0.0107902332038 0.711454260086 -0.0106554717939 0.702568763605" contype="2" conaffinity="61" friction="1 0.005 0.0001" />
          <body name="FL_link2" pos="0.134 6.86891789283e-19 2.77555756156e-17" quat="0.797175191421 0.330200775874 0.193427136201 -0.466974415547">
            <joint name="FL_knee" type="hinge" axis="0 0 1" range="-1.20903368194 0.650776503204" limited="true" damping="0.02" armature="0.005" />
            <inertial pos="0.108978147327 -0.00181130286631 -0.00352736879816" mass="0.052908153" fullinertia="3.05501881318e-06 0.000181710542506 0.000181756254171 6.31505593726e-07 -6.51427622481e-06 -1.06777958875e-07" />
            <geom name="FL_link2_visual0" type="mesh" class="visual" mesh="link2_visual0" />
            <geom name="FL_link2_collision0" type="capsule" class="collision" size="0.008 0.0670361237768" pos="0.067 -0.00203293199591 -0.00490793199591" quat="0.0106554717939 0.702568763605 -0.0107902332038 0.711454260086" contype="2" conaffinity="61" friction="1 0.005 0.0001" />
            <geom name="FL_link2_collision1" type="capsule" class="collision" size="0.008 0.00525" pos="0.13925 -0.00406586399182 -0.00406586399182" quat="2.53835746597e-09 0.707106781187 0 0.707106781187" contype="2" conaffinity="61" friction="1 0.005 0.0001" />
            <geom name="FL_link2_collision2" type="capsule" class="collision" size="0.008 0.00605832308953" pos="0.150420553774 -0.00315748035404 -0.00315748035404" quat="0.0489653908525 -0.64944228724 -0.0570510736303 -0.75668506067" contype="2" conaffinity="61" friction="1 0.005 0.0001" />
            <geom name="FL_foot" type="sphere" class="foot" size="0.015" pos="0.171 0 0" contype="2" conaffinity="61" friction="1 0.005 0.0001" />
            <site name="FL_foot" size="0.015" class="foot" pos="0.171 0 -2.08166817117e-17" quat="0.382683432365 0.923879532511 -7.45058059692e-09 0" />
          </body>
        </body>
      </body>
      <body name="FR_hip" pos="0.15 -0.06 0" quat="0.400258937805 0.916402085717 0 0">
        <joint name="FR_hip" type="hinge" axis="-1 -0 0" range="-0.6 0.6" limited="true" damping="0.02" armature="0.005" />
        <inertial pos="5.94040987394e-20 0.0301731128979 -0.000115395880558" mass="0.478" fullinertia="0.000140227392636 0.000210656768761 0.000180578214258 1.08504883727e-21 -1.16453776298e-22 -2.00320852651e-07" />
        <geom name="FR_hip_visual0" type="mesh" class="visual" mesh="hip_visual0_mirror" />
        <geom name="FR_hip_visual1" type="mesh" class="visual" mesh="hip_visual1_mirror" />
        <geom name="FR_hip_collision0" type="box" class="collision" size="0.0179730598007 0.0180090065257 0.0370646046607" pos="0.000938523383346 0.0160570421231 -0.000474397747637" quat="0.655338758697 0.671347180957 -0.237207733209 0.252104274609" contype="4" conaffinity="59" friction="1 0.005 0.0001" />
        <geom name="FR_hip_collision1" type="box" class="collision" size="0.0285 0.017 0.02325" pos="0 0.03055 0" contype="4" conaffinity="59" friction="1 0.005 0.0001" />
        <body name="FR_link1" pos="0 0.0728 -6.0240729252e-18" quat="0.37546000163 0.37546000163 -0.599190943837 0.599190943837">
          <joint name="FR_thigh" type="hinge" axis="-0 -0 1" range="-1.92793432498 2.46855006079" limited="true" damping="0.02" armature="0.005" />
          <inertial pos="0.0698528025421 -0.00221627172662 -0.00631517154277" mass="0.037611523" fullinertia="1.86581343585e-06 9.93152801606e-05 9.93101017986e-05 3.50715537076e-06 -4.36535462492e-06 1.01274198493e-07" />
          <geom name="FR_link1_visual0" type="mesh" class="visual" mesh="link1_visual0_mirror" />
          <geom name="FR_link1_collision0" type="capsule" class="collision" size="0.008 0.0670361237768" pos="0.067 -0.00203293199591 -0.00490793199591" quat="0.0107902332038 -0.711454260086 0.0106554717939 0.702568763605" contype="4" conaffinity="59" friction="1 0.005 0.0001" />
          <body name="FR_link2" pos="0.134 6.86891789283e-19 -2.77555756156e-17" quat="0.797175191421 -0.330200775874 -0.193427136201 -0.466974415547">
            <joint name="FR_knee" type="hinge" axis="-0 -0 1" range="-1.20903368194 0.650776503204" limited="true" damping="0.02" armature="0.005" />
            <inertial pos="0.108978147327 -0.00181130286631 0.00352736879816" mass="0.052908153" fullinertia="3.05501881318e-06 0.000181710542506 0.000181756254171 6.31505593726e-07 6.51427622481e-06 1.06777958875e-07" />
            <geom name="FR_link2_visual0" type="mesh" class="visual" mesh="link2_visual0_mirror" />
            <geom name="FR_link2_collision0" type="capsule" class="collision" size="0.008 0.0670361237768" pos="0.067 -0.00203293199591 0.00490793199591" quat="0.0106554717939 -0.702568763605 0.0107902332038 0.711454260086" contype="4" conaffinity="59" friction="1 0.005 0.0001" />
            <geom name="FR_link2_collision1" type="capsule" class="collision" size="0.008 0.00525" pos="0.13925 -0.00406586399182 0.00406586399182" quat="2.53835746597e-09 -0.707106781187 0 0.707106781187" contype="4" conaffinity="59" friction="1 0.005 0.0001" />
            <geom name="FR_link2_collision2" type="capsule" class="collision" size="0.008 0.00605832308953" pos="0.150420553774 -0.00315748035404 0.00315748035404" quat="0.0489653908525 0.64944228724 0.0570510736303 -0.75668506067" contype="4" conaffinity="59" friction="1 0.005 0.0001" />
            <geom name="FR_foot" type="sphere" class="foot" size="0.015" pos="0.171 0 0" contype="4" conaffinity="59" friction="1 0.005 0.0001" />
            <site name="FR_foot" size="0.015" class="foot" pos="0.171 0 2.08166817117e-17" quat="0.382683432365 -0.923879532511 7.45058059692e-09 0" />
          </body>
        </body>
      </body>
      <body name="RL_hip" pos="-0.15 0.06 0" quat="0.916402085717 0.400258937805 0 0">
        <joint name="RL_hip" type="hinge" axis="1 0 0" range="-0.6 0.6" limited="true" damping="0.02" armature="0.005" />
        <inertial pos="5.94040987394e-20 0.0301731128979 0.000115395880558" mass="0.478" fullinertia="0.000140227392636 0.000210656768761 0.000180578214258 1.08504883727e-21 1.16453776298e-22 2.00320852651e-07" />
        <geom name="RL_hip_visual0" type="mesh" class="visual" mesh="hip_visual0" />
        <geom name="RL_hip_visual1" type="mesh" class="visual" mesh="hip_visual1" />
        <geom name="RL_hip_collision0" type="box" class="collision" size="0.0179730598007 0.0180090065257 0.0370646046607" pos="0.000938523383346 0.0160570421231 0.000474397747637" quat="0.655338758697 -0.671347180957 0.237207733209 0.252104274609" contype="8" conaffinity="55" friction="1 0.005 0.0001" />
        <geom name="RL_hip_collision1" type="box" class="collision" size="0.0285 0.017 0.02325" pos="0 0.03055 0" contype="8" conaffinity="55" friction="1 0.005 0.0001" />
        <body name="RL_link1" pos="0 0.0728 6.0240729252e-18" quat="0.37546000163 -0.37546000163 0.599190943837 0.599190943837">
          <joint name="RL_thigh" type="hinge" axis="0 0 1" range="-1.92793432498 2.46855006079" limited="true" damping="0.02" armature="0.005" />
          <inertial pos="0.0698528025421 -0.00221627172662 0.00631517154277" mass="0.037611523" fullinertia="1.86581343585e-06 9.93152801606e-05 9.93101017986e-05 3.50715537076e-06 4.36535462492e-06 -1.01274198493e-07" />
          <geom name="RL_link1_visual0" type="mesh" class="visual" mesh="link1_visual0" />
          <geom name="RL_link1_collision0" type="capsule" class="collision" size="0.008 0.0670361237768" pos="0.067 -0.00203293199591 0.00490793199591" quat="0.0107902332038 0.711454260086 -0.0106554717939 0.702568763605" contype="8" conaffinity="55" friction="1 0.005 0.0001" />
          <body name="RL_link2" pos="0.134 6.86891789283e-19 2.77555756156e-17" quat="0.797175191421 0.330200775874 0.193427136201 -0.466974415547">
            <joint name="RL_knee" type="hinge" axis="0 0 1" range="-1.20903368194 0.650776503204" limited="true" damping="0.02" armature="0.005" />
            <inertial pos="0.108978147327 -0.00181130286631 -0.00352736879816" mass="0.052908153" fullinertia="3.05501881318e-06 0.000181710542506 0.000181756254171 6.31505593726e-07 -6.51427622481e-06 -1.06777958875e-07" />
            <geom name="RL_link2_visual0" type="mesh" class="visual" mesh="link2_visual0" />
            <geom name="RL_link2_collision0" type="capsule" class="collision" size="0.008 0.0670361237768" pos="0.067 -0.00203293199591 -0.00490793199591" quat="0.0106554717939 0.702568763605 -0.0107902332038 0.711454260086" contype="8" conaffinity="55" friction="1 0.005 0.0001" />
            <geom name="RL_link2_collision1" type="capsule" class="collision" size="0.008 0.00525" pos="0.13925 -0.00406586399182 -0.00406586399182" quat="2.53835746597e-09 0.707106781187 0 0.707106781187" contype="8" conaffinity="55" friction="1 0.005 0.0001" />
            <geom name="RL_link2_collision2" type="capsule" class="collision" size="0.008 0.00605832308953" pos="0.150420553774 -0.00315748035404 -0.00315748035404" quat="0.0489653908525 -0.64944228724 -0.0570510736303 -0.75668506067" contype="8" conaffinity="55" friction="1 0.005 0.0001" />
            <geom name="RL_foot" type="sphere" class="foot" size="0.015" pos="0.171 0 0" contype="8" conaffinity="55" friction="1 0.005 0.0001" />
            <site name="RL_foot" size="0.015" class="foot" pos="0.171 0 -2.08166817117e-17" quat="0.382683432365 0.923879532511 -7.45058059692e-09 0" />
          </body>
        </body>
      </body>
      <body name="RR_hip" pos="-0.15 -0.06 0" quat="0.400258937805 0.916402085717 0 0">
        <joint name="RR_hip" type="hinge" axis="-1 -0 0" range="-0.6 0.6" limited="true" damping="0.02" armature="0.005" />
        <inertial pos="5.94040987394e-20 0.0301731128979 -0.000115395880558" mass="0.478" fullinertia="0.000140227392636 0.000210656768761 0.000180578214258 1.08504883727e-21 -1.16453776298e-22 -2.00320852651e-07" />
        <geom name="RR_hip_visual0" type="mesh" class="visual" mesh="hip_visual0_mirror" />
        <geom name="RR_hip_visual1" type="mesh" class="visual" mesh="hip_visual1_mirror" />
        <geom name="RR_hip_collision0" type="box" class="collision" size="0.0179730598007 0.0180090065257 0.0370646046607" pos="0.000938523383346 0.0160570421231 -0.000474397747637" quat="0.655338758697 0.671347180957 -0.237207733209 0.252104274609" contype="16" conaffinity="47" friction="1 0.005 0.0001" />
        <geom name="RR_hip_collision1" type="box" class="collision" size="0.0285 0.017 0.02325" pos="0 0.03055 0" contype="16" conaffinity="47" friction="1 0.005 0.0001" />
        <body name="RR_link1" pos="0 0.0728 -6.0240729252e-18" quat="0.37546000163 0.37546000163 -0.599190943837 0.599190943837">
          <joint name="RR_thigh" type="hinge" axis="-0 -0 1" range="-1.92793432498 2.46855006079" limited="true" damping="0.02" armature="0.005" />
          <inertial pos="0.0698528025421 -0.00221627172662 -0.00631517154277" mass="0.037611523" fullinertia="1.86581343585e-06 9.93152801606e-05 9.93101017986e-05 3.50715537076e-06 -4.36535462492e-06 1.01274198493e-07" />
          <geom name="RR_link1_visual0" type="mesh" class="visual" mesh="link1_visual0_mirror" />
          <geom name="RR_link1_collision0" type="capsule" class="collision" size="0.008 0.0670361237768" pos="0.067 -0.00203293199591 -0.00490793199591" quat="0.0107902332038 -0.711454260086 0.0106554717939 0.702568763605" contype="16" conaffinity="47" friction="1 0.005 0.0001" />
          <body name="RR_link2" pos="0.134 6.86891789283e-19 -2.77555756156e-17" quat="0.797175191421 -0.330200775874 -0.193427136201 -0.466974415547">
            <joint name="RR_knee" type="hinge" axis="-0 -0 1" range="-1.20903368194 0.650776503204" limited="true" damping="0.02" armature="0.005" />
            <inertial pos="0.108978147327 -0.00181130286631 0.00352736879816" mass="0.052908153" fullinertia="3.05501881318e-06 0.000181710542506 0.000181756254171 6.31505593726e-07 6.51427622481e-06 1.06777958875e-07" />
            <geom name="RR_link2_visual0" type="mesh" class="visual" mesh="link2_visual0_mirror" />
            <geom name="RR_link2_collision0" type="capsule" class="collision" size="0.008 0.0670361237768" pos="0.067 -0.00203293199591 0.00490793199591" quat="0.0106554717939 -0.702568763605 0.0107902332038 0.711454260086" contype="16" conaffinity="47" friction="1 0.005 0.0001" />
            <geom name="RR_link2_collision1" type="capsule" class="collision" size="0.008 0.00525" pos="0.13925 -0.00406586399182 0.00406586399182" quat="2.53835746597e-09 -0.707106781187 0 0.707106781187" contype="16" conaffinity="47" friction="1 0.005 0.0001" />
            <geom name="RR_link2_collision2" type="capsule" class="collision" size="0.008 0.00605832308953" pos="0.150420553774 -0.00315748035404 0.00315748035404" quat="0.0489653908525 0.64944228724 0.0570510736303 -0.75668506067" contype="16" conaffinity="47" friction="1 0.005 0.0001" />
            <geom name="RR_foot" type="sphere" class="foot" size="0.015" pos="0.171 0 0" contype="16" conaffinity="47" friction="1 0.005 0.0001" />
            <site name="RR_foot" size="0.015" class="foot" pos="0.171 0 2.08166817117e-17" quat="0.382683432365 -0.923879532511 7.45058059692e-09 0" />
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <contact>
    <exclude body1="base" body2="FL_hip" />
    <exclude body1="base" body2="FR_hip" />
    <exclude body1="base" body2="RL_hip" />
    <exclude body1="base" body2="RR_hip" />
  </contact>
  <actuator>
    <position name="FL_hip" joint="FL_hip" kp="20" kv="0.5" forcerange="-6.9 6.9" forcelimited="true" user="6.9 7.53982236862" ctrlrange="-0.6 0.6" ctrllimited="true" />
    <position name="FL_thigh" joint="FL_thigh" kp="20" kv="0.5" forcerange="-6.9 6.9" forcelimited="true" user="6.9 7.53982236862" ctrlrange="-1.92793432498 2.46855006079" ctrllimited="true" />
    <position name="FL_knee" joint="FL_knee" kp="20" kv="0.5" forcerange="-6.9 6.9" forcelimited="true" user="6.9 7.53982236862" ctrlrange="-1.20903368194 0.650776503204" ctrllimited="true" />
    <position name="FR_hip" joint="FR_hip" kp="20" kv="0.5" forcerange="-6.9 6.9" forcelimited="true" user="6.9 7.53982236862" ctrlrange="-0.6 0.6" ctrllimited="true" />
    <position name="FR_thigh" joint="FR_thigh" kp="20" kv="0.5" forcerange="-6.9 6.9" forcelimited="true" user="6.9 7.53982236862" ctrlrange="-1.92793432498 2.46855006079" ctrllimited="true" />
    <position name="FR_knee" joint="FR_knee" kp="20" kv="0.5" forcerange="-6.9 6.9" forcelimited="true" user="6.9 7.53982236862" ctrlrange="-1.20903368194 0.650776503204" ctrllimited="true" />
    <position name="RL_hip" joint="RL_hip" kp="20" kv="0.5" forcerange="-6.9 6.9" forcelimited="true" user="6.9 7.53982236862" ctrlrange="-0.6 0.6" ctrllimited="true" />
    <position name="RL_thigh" joint="RL_thigh" kp="20" kv="0.5" forcerange="-6.9 6.9" forcelimited="true" user="6.9 7.53982236862" ctrlrange="-1.92793432498 2.46855006079" ctrllimited="true" />
    <position name="RL_knee" joint="RL_knee" kp="20" kv="0.5" forcerange="-6.9 6.9" forcelimited="true" user="6.9 7.53982236862" ctrlrange="-1.20903368194 0.650776503204" ctrllimited="true" />
    <position name="RR_hip" joint="RR_hip" kp="20" kv="0.5" forcerange="-6.9 6.9" forcelimited="true" user="6.9 7.53982236862" ctrlrange="-0.6 0.6" ctrllimited="true" />
    <position name="RR_thigh" joint="RR_thigh" kp="20" kv="0.5" forcerange="-6.9 6.9" forcelimited="true" user="6.9 7.53982236862" ctrlrange="-1.92793432498 2.46855006079" ctrllimited="true" />
    <position name="RR_knee" joint="RR_knee" kp="20" kv="0.5" forcerange="-6.9 6.9" forcelimited="true" user="6.9 7.53982236862" ctrlrange="-1.20903368194 0.650776503204" ctrllimited="true" />
  </actuator>
</mujoco>
