<mujoco model="spherical_a45">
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
    <mesh name="link3_visual0" file="link3_visual0.stl" inertia="exact" />
    <mesh name="link3_visual0_mirror" file="link3_visual0_mirror.stl" inertia="exact" />
    <mesh name="link4_visual0" file="link4_visual0.stl" inertia="exact" />
    <mesh name="link4_visual0_mirror" file="link4_visual0_mirror.stl" inertia="exact" />
  </asset>
  <worldbody>
    <body name="base" pos="0 0 0.203308178304" childclass="linkforge">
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
        <inertial pos="0 0.0940377088019 0.000299197392064" mass="0.478" fullinertia="0.000228217665962 0.000209004613343 0.000266909188744 -7.17966922302e-23 -2.0886310467e-22 4.91595111835e-06" />
        <geom name="FL_hip_visual0" type="mesh" class="visual" mesh="hip_visual0" />
        <geom name="FL_hip_visual1" type="mesh" class="visual" mesh="hip_visual1" />
        <geom name="FL_hip_collision0" type="box" class="collision" size="0.0179573732508 0.0179735319632 0.0697907249038" pos="0.00079414222602 0.0487521807721 0.000388519503405" quat="0.660019686003 -0.666762154613 0.241506332686 0.247945426527" contype="2" conaffinity="61" friction="1 0.005 0.0001" />
        <geom name="FL_hip_collision1" type="box" class="collision" size="0.0285 0.017 0.02325" pos="0 0.0963 0" contype="2" conaffinity="61" friction="1 0.005 0.0001" />
        <body name="FL_link4" pos="0 0.0728 6.0240729252e-18" quat="0.527909159521 -0.527909159521 -0.470438007918 -0.470438007918">
          <joint name="FL_motor_a" type="hinge" axis="0 0 1" range="-1.2773628463 1.29917946195" limited="true" damping="0.02" armature="0.005" />
          <inertial pos="-6.70061274567e-18 -0.0171312508682 0.0693492727496" mass="0.023810636" fullinertia="1.31276075444e-05 3.24083956195e-06 1.07666461549e-05 -1.94686728333e-21 -8.48684548841e-22 -4.69518456321e-06" />
          <geom name="FL_link4_visual0" type="mesh" class="visual" mesh="link4_visual0" />
          <geom name="FL_link4_collision0" type="capsule" class="collision" size="0.008 0.0140439165006" pos="-1.09573515205e-17 -0.039225222974 0.0587046947447" quat="0.623612506493 -0.333327829239 0.333327829239 0.623612506493" contype="2" conaffinity="61" friction="1 0.005 0.0001" />
          <geom name="FL_link4_collision1" type="capsule" class="collision" size="0.008 0.0140439165006" pos="-6.09964895116e-18 -0.013774066583 0.0692469089" quat="0.546600933501 -0.448583793171 0.448583793171 0.546600933501" contype="2" conaffinity="61" friction="1 0.005 0.0001" />
          <body name="FL_link3" pos="-1.31968184106e-18 2.08950675909e-19 0" quat="0.330200775874 -0.797175191421 -0.466974415547 -0.193427136201">
            <joint name="FL_j4" type="hinge" axis="0 0 1" range="-1.77063649564 0.516424026939" limited="true" damping="0.002" armature="0.0001" />
            <inertial pos="9.64678486473e-18 -0.0162945387984 -0.0553779161985" mass="0.018703919" fullinertia="7.39413415873e-06 1.52796854792e-06 6.39278973007e-06 -1.40505549617e-22 9.04905427965e-23 2.2396124002e-06" />
            <geom name="FL_link3_visual0" type="mesh" class="visual" mesh="link3_visual0" />
            <geom name="FL_link3_collision0" type="capsule" class="collision" size="0.008 0.011705419321" pos="9.46774637268e-18 -0.0326937064065 -0.0489295894109" quat="0.333327829239 -0.623612506493 0.623612506493 0.333327829239" contype="2" conaffinity="61" friction="1 0.005 0.0001" />
            <geom name="FL_link3_collision1" type="capsule" class="collision" size="0.008 0.011705419321" pos="9.79189493747e-18 -0.011480502971 -0.0577163859753" quat="0.448583793171 -0.546600933501 0.546600933501 0.448583793171" contype="2" conaffinity="61" friction="1 0.005 0.0001" />
            <site name="FL_j3_b0" size="0.003" class="closure" pos="7.50397106115e-18 -0.0106066017178 -0.0106066017178" quat="0.353553390593 -0.146446609407 -0.353553390593 -0.853553390593" />
            <site name="FL_j3_b1" size="0.003" class="closure" pos="6.37381674666e-18 0.0106066017178 0.0106066017178" quat="0.353553390593 -0.146446609407 -0.353553390593 -0.853553390593" />
          </body>
        </body>
        <body name="FL_link1" pos="0 0.0728 6.0240729252e-18" quat="0.232605957689 -0.232605957689 0.667753299092 0.667753299092">
          <joint name="FL_motor_b" type="hinge" axis="0 0 1" range="-1.67377075266 3.21882347299" limited="true" damping="0.02" armature="0.005" />
          <inertial pos="4.97755891146e-18 -0.0234114798846 0.049688740568" mass="0.022024319" fullinertia="9.44413977842e-06 1.56605831494e-06 8.68253149884e-06 -6.54425890559e-22 -2.03283342312e-22 -1.92620214241e-06" />
          <geom name="FL_link1_visual0" type="mesh" class="visual" mesh="link1_visual0" />
          <geom name="FL_link1_collision0" type="capsule" class="collision" size="0.008 0.011705419321" pos="5.91341161246e-18 -0.011480502971 0.0577163859753" quat="0.448583793171 0.546600933501 -0.546600933501 0.448583793171" contype="2" conaffinity="61" friction="1 0.005 0.0001" />
          <geom name="FL_link1_collision1" type="capsule" class="collision" size="0.008 0.011705419321" pos="4.19000471397e-18 -0.0326937064065 0.0489295894109" quat="0.333327829239 0.623612506493 -0.623612506493 0.333327829239" contype="2" conaffinity="61" friction="1 0.005 0.0001" />
          <body name="FL_link2" pos="1.56753071586e-18 -3.85737315281e-19 0" quat="0.797175191421 0.330200775874 0.193427136201 -0.466974415547">
            <joint name="FL_j2" type="hinge" axis="0 0 1" range="-1.77063649564 0.516424026939" limited="true" damping="0.002" armature="0.0001" />
            <inertial pos="0.104826723622 0.019712469516 0.043384878373" mass="0.085591871" fullinertia="9.93605609777e-05 0.000868630455676 0.000820124315354 0.000108835425654 0.000225021295527 -2.80572981126e-05" />
            <geom name="FL_link2_visual0" type="mesh" class="visual" mesh="link2_visual0" />
            <geom name="FL_link2_collision0" type="capsule" class="collision" size="0.008 0.0140439165006" pos="5.49096351866e-19 0.013774066583 0.0692469089" quat="0.448583793171 -0.546600933501 0.546600933501 0.448583793171" contype="2" conaffinity="61" friction="1 0.005 0.0001" />
            <geom name="FL_link2_collision1" type="capsule" class="collision" size="0.008 0.0140439165006" pos="2.42266201493e-18 0.039225222974 0.0587046947447" quat="0.333327829239 -0.623612506493 0.623612506493 0.333327829239" contype="2" conaffinity="61" friction="1 0.005 0.0001" />
            <geom name="FL_link2_collision2" type="capsule" class="collision" size="0.008 0.0158276646646" pos="1.8842949034e-18 0.0336051182062 0.0811299321385" quat="0.693519922661 -0.137949689641 0.137949689641 0.693519922661" contype="2" conaffinity="61" friction="1 0.005 0.0001" />
            <geom name="FL_link2_collision3" type="capsule" class="collision" size="0.008 0.00525" pos="2.22392013463e-18 0.0376530152264 0.0909024200239" quat="0.137949689641 0.693519922661 -0.693519922661 0.137949689641" contype="2" conaffinity="61" friction="1 0.005 0.0001" />
            <geom name="FL_link2_collision4" type="capsule" class="collision" size="0.008 0.123460380729" pos="0.115390246402 0.0188426137135 0.0454900935776" quat="0.0556511862066 0.814074122827 -0.039426874639 0.576742394465" contype="2" conaffinity="61" friction="1 0.005 0.0001" />
            <geom name="FL_foot" type="sphere" class="foot" size="0.015" pos="0.2448 0 0" contype="2" conaffinity="61" friction="1 0.005 0.0001" />
            <site name="FL_foot" size="0.015" class="foot" pos="0.2448 0 -6.93889390391e-18" quat="0.382683432365 0.923879532511 -0 0" />
            <site name="FL_j3_a0" size="0.003" class="closure" pos="6.87762977095e-19 0.0106066017178 0.0106066017178" quat="0.382683432365 0.923879532511 -0 0" />
            <site name="FL_j3_a1" size="0.003" class="closure" pos="-6.87762977095e-19 -0.0106066017178 -0.0106066017178" quat="0.382683432365 0.923879532511 -0 0" />
          </body>
        </body>
      </body>
      <body name="FR_hip" pos="0.15 -0.06 0" quat="0.400258937805 0.916402085717 0 0">
        <joint name="FR_hip" type="hinge" axis="-1 -0 0" range="-0.6 0.6" limited="true" damping="0.02" armature="0.005" />
        <inertial pos="0 0.0940377088019 -0.000299197392064" mass="0.478" fullinertia="0.000228217665962 0.000209004613343 0.000266909188744 -7.17966922302e-23 2.0886310467e-22 -4.91595111835e-06" />
        <geom name="FR_hip_visual0" type="mesh" class="visual" mesh="hip_visual0_mirror" />
        <geom name="FR_hip_visual1" type="mesh" class="visual" mesh="hip_visual1_mirror" />
        <geom name="FR_hip_collision0" type="box" class="collision" size="0.0179573732508 0.0179735319632 0.0697907249038" pos="0.00079414222602 0.0487521807721 -0.000388519503405" quat="0.660019686003 0.666762154613 -0.241506332686 0.247945426527" contype="4" conaffinity="59" friction="1 0.005 0.0001" />
        <geom name="FR_hip_collision1" type="box" class="collision" size="0.0285 0.017 0.02325" pos="0 0.0963 0" contype="4" conaffinity="59" friction="1 0.005 0.0001" />
        <body name="FR_link4" pos="0 0.0728 -6.0240729252e-18" quat="0.527909159521 0.527909159521 0.470438007918 -0.470438007918">
          <joint name="FR_motor_a" type="hinge" axis="-0 -0 1" range="-1.2773628463 1.29917946195" limited="true" damping="0.02" armature="0.005" />
          <inertial pos="-6.70061274567e-18 -0.0171312508682 -0.0693492727496" mass="0.023810636" fullinertia="1.31276075444e-05 3.24083956195e-06 1.07666461549e-05 -1.94686728333e-21 8.48684548841e-22 4.69518456321e-06" />
          <geom name="FR_link4_visual0" type="mesh" class="visual" mesh="link4_visual0_mirror" />
          <geom name="FR_link4_collision0" type="capsule" class="collision" size="0.008 0.0140439165006" pos="-1.09573515205e-17 -0.039225222974 -0.0587046947447" quat="0.623612506493 0.333327829239 -0.333327829239 0.623612506493" contype="4" conaffinity="59" friction="1 0.005 0.0001" />
          <geom name="FR_link4_collision1" type="capsule" class="collision" size="0.008 0.0140439165006" pos="-6.09964895116e-18 -0.013774066583 -0.0692469089" quat="0.546600933501 0.448583793171 -0.448583793171 0.546600933501" contype="4" conaffinity="59" friction="1 0.005 0.0001" />
          <body name="FR_link3" pos="-1.31968184106e-18 2.08950675909e-19 0" quat="0.330200775874 0.797175191421 0.466974415547 -0.193427136201">
            <joint name="FR_j4" type="hinge" axis="-0 -0 1" range="-1.77063649564 0.516424026939" limited="true" damping="0.002" armature="0.0001" />
            <inertial pos="9.64678486473e-18 -0.0162945387984 0.0553779161985" mass="0.018703919" fullinertia="7.39413415873e-06 1.52796854792e-06 6.39278973007e-06 -1.40505549617e-22 -9.04905427965e-23 -2.2396124002e-06" />
            <geom name="FR_link3_visual0" type="mesh" class="visual" mesh="link3_visual0_mirror" />
            <geom name="FR_link3_collision0" type="capsule" class="collision" size="0.008 0.011705419321" pos="9.46774637268e-18 -0.0326937064065 0.0489295894109" quat="0.333327829239 0.623612506493 -0.623612506493 0.333327829239" contype="4" conaffinity="59" friction="1 0.005 0.0001" />
            <geom name="FR_link3_collision1" type="capsule" class="collision" size="0.008 0.011705419321" pos="9.79189493747e-18 -0.011480502971 0.0577163859753" quat="0.448583793171 0.546600933501 -0.546600933501 0.448583793171" contype="4" conaffinity="59" friction="1 0.005 0.0001" />
            <site name="FR_j3_b0" size="0.003" class="closure" pos="6.37381674666e-18 0.0106066017178 -0.0106066017178" quat="0.353553390593 0.146446609407 0.353553390593 -0.853553390593" />
            <site name="FR_j3_b1" size="0.003" class="closure" pos="7.50397106115e-18 -0.0106066017178 0.0106066017178" quat="0.353553390593 0.146446609407 0.353553390593 -0.853553390593" />
          </body>
        </body>
        <body name="FR_link1" pos="0 0.0728 -6.0240729252e-18" quat="0.232605957689 0.232605957689 -0.667753299092 0.667753299092">
          <joint name="FR_motor_b" type="hinge" axis="-0 -0 1" range="-1.67377075266 3.21882347299" limited="true" damping="0.02" armature="0.005" />
          <inertial pos="4.97755891146e-18 -0.0234114798846 -0.049688740568" mass="0.022024319" fullinertia="9.44413977842e-06 1.56605831494e-06 8.68253149884e-06 -6.54425890559e-22 2.03283342312e-22 1.92620214241e-06" />
          <geom name="FR_link1_visual0" type="mesh" class="visual" mesh="link1_visual0_mirror" />
          <geom name="FR_link1_collision0" type="capsule" class="collision" size="0.008 0.011705419321" pos="5.91341161246e-18 -0.011480502971 -0.0577163859753" quat="0.448583793171 -0.546600933501 0.546600933501 0.448583793171" contype="4" conaffinity="59" friction="1 0.005 0.0001" />
          <geom name="FR_link1_collision1" type="capsule" class="collision" size="0.008 0.011705419321" pos="4.19000471397e-18 -0.0326937064065 -0.0489295894109" quat="0.333327829239 -0.623612506493 0.623612506493 0.333327829239" contype="4" conaffinity="59" friction="1 0.005 0.0001" />
          <body name="FR_link2" pos="1.56753071586e-18 -3.85737315281e-19 0" quat="0.797175191421 -0.330200775874 -0.193427136201 -0.466974415547">
            <joint name="FR_j2" type="hinge" axis="-0 -0 1" range="-1.77063649564 0.516424026939" limited="true" damping="0.002" armature="0.0001" />
            <inertial pos="0.104826723622 0.019712469516 -0.043384878373" mass="0.085591871" fullinertia="9.93605609777e-05 0.000868630455676 0.000820124315354 0.000108835425654 -0.000225021295527 2.80572981126e-05" />
            <geom name="FR_link2_visual0" type="mesh" class="visual" mesh="link2_visual0_mirror" />
            <geom name="FR_link2_collision0" type="capsule" class="collision" size="0.008 0.0140439165006" pos="5.49096351866e-19 0.013774066583 -0.0692469089" quat="0.448583793171 0.546600933501 -0.546600933501 0.448583793171" contype="4" conaffinity="59" friction="1 0.005 0.0001" />
            <geom name="FR_link2_collision1" type="capsule" class="collision" size="0.008 0.0140439165006" pos="2.42266201493e-18 0.039225222974 -0.0587046947447" quat="0.333327829239 0.623612506493 -0.623612506493 0.333327829239" contype="4" conaffinity="59" friction="1 0.005 0.0001" />
            <geom name="FR_link2_collision2" type="capsule" class="collision" size="0.008 0.0158276646646" pos="1.8842949034e-18 0.0336051182062 -0.0811299321385" quat="0.693519922661 0.137949689641 -0.137949689641 0.693519922661" contype="4" conaffinity="59" friction="1 0.005 0.0001" />
            <geom name="FR_link2_collision3" type="capsule" class="collision" size="0.008 0.00525" pos="2.22392013463e-18 0.0376530152264 -0.0909024200239" quat="0.137949689641 -0.693519922661 0.693519922661 0.137949689641" contype="4" conaffinity="59" friction="1 0.005 0.0001" />
            <geom name="FR_link2_collision4" type="capsule" class="collision" size="0.008 0.123460380729" pos="0.115390246402 0.0188426137135 -0.0454900935776" quat="0.0556511862066 -0.814074122827 0.039426874639 0.576742394465" contype="4" conaffinity="59" friction="1 0.005 0.0001" />
            <geom name="FR_foot" type="sphere" class="foot" size="0.015" pos="0.2448 0 0" contype="4" conaffinity="59" friction="1 0.005 0.0001" />
            <site name="FR_foot" size="0.015" class="foot" pos="0.2448 0 6.93889390391e-18" quat="0.382683432365 -0.923879532511 0 0" />
            <site name="FR_j3_a0" size="0.003" class="closure" pos="-6.87762977095e-19 -0.0106066017178 0.0106066017178" quat="0.382683432365 -0.923879532511 0 0" />
            <site name="FR_j3_a1" size="0.003" class="closure" pos="6.87762977095e-19 0.0106066017178 -0.0106066017178" quat="0.382683432365 -0.923879532511 0 0" />
          </body>
        </body>
      </body>
      <body name="RL_hip" pos="-0.15 0.06 0" quat="0.916402085717 0.400258937805 0 0">
        <joint name="RL_hip" type="hinge" axis="1 0 0" range="-0.6 0.6" limited="true" damping="0.02" armature="0.005" />
        <inertial pos="0 0.0940377088019 0.000299197392064" mass="0.478" fullinertia="0.000228217665962 0.000209004613343 0.000266909188744 -7.17966922302e-23 -2.0886310467e-22 4.91595111835e-06" />
        <geom name="RL_hip_visual0" type="mesh" class="visual" mesh="hip_visual0" />
        <geom name="RL_hip_visual1" type="mesh" class="visual" mesh="hip_visual1" />
        <geom name="RL_hip_collision0" type="box" class="collision" size="0.0179573732508 0.0179735319632 0.0697907249038" pos="0.00079414222602 0.0487521807721 0.000388519503405" quat="0.660019686003 -0.666762154613 0.241506332686 0.247945426527" contype="8" conaffinity="55" friction="1 0.005 0.0001" />
        <geom name="RL_hip_collision1" type="box" class="collision" size="0.0285 0.017 0.02325" pos="0 0.0963 0" contype="8" conaffinity="55" friction="1 0.005 0.0001" />
        <body name="RL_link4" pos="0 0.0728 6.0240729252e-18" quat="0.527909159521 -0.527909159521 -0.470438007918 -0.470438007918">
          <joint name="RL_motor_a" type="hinge" axis="0 0 1" range="-1.2773628463 1.29917946195" limited="true" damping="0.02" armature="0.005" />
          <inertial pos="-6.70061274567e-18 -0.0171312508682 0.0693492727496" mass="0.023810636" fullinertia="1.31276075444e-05 3.24083956195e-06 1.07666461549e-05 -1.94686728333e-21 -8.48684548841e-22 -4.69518456321e-06" />
          <geom name="RL_link4_visual0" type="mesh" class="visual" mesh="link4_visual0" />
          <geom name="RL_link4_collision0" type="capsule" class="collision" size="0.008 0.0140439165006" pos="-1.09573515205e-17 -0.039225222974 0.0587046947447" quat="0.623612506493 -0.333327829239 0.333327829239 0.623612506493" contype="8" conaffinity="55" friction="1 0.005 0.0001" />
          <geom name="RL_link4_collision1" type="capsule" class="collision" size="0.008 0.0140439165006" pos="-6.09964895116e-18 -0.013774066583 0.0692469089" quat="0.546600933501 -0.448583793171 0.448583793171 0.546600933501" contype="8" conaffinity="55" friction="1 0.005 0.0001" />
          <body name="RL_link3" pos="-1.31968184106e-18 2.08950675909e-19 0" quat="0.330200775874 -0.797175191421 -0.466974415547 -0.193427136201">
            <joint name="RL_j4" type="hinge" axis="0 0 1" range="-1.77063649564 0.516424026939" limited="true" damping="0.002" armature="0.0001" />
            <inertial pos="9.64678486473e-18 -0.0162945387984 -0.0553779161985" mass="0.018703919" fullinertia="7.39413415873e-06 1.52796854792e-06 6.39278973007e-06 -1.40505549617e-22 9.04905427965e-23 2.2396124002e-06" />
            <geom name="RL_link3_visual0" type="mesh" class="visual" mesh="link3_visual0" />
            <geom name="RL_link3_collision0" type="capsule" class="collision" size="0.008 0.011705419321" pos="9.46774637268e-18 -0.0326937064065 -0.0489295894109" quat="0.333327829239 -0.623612506493 0.623612506493 0.333327829239" contype="8" conaffinity="55" friction="1 0.005 0.0001" />
            <geom name="RL_link3_collision1" type="capsule" class="collision" size="0.008 0.011705419321" pos="9.79189493747e-18 -0.011480502971 -0.0577163859753" quat="0.448583793171 -0.546600933501 0.546600933501 0.448583793171" contype="8" conaffinity="55" friction="1 0.005 0.0001" />
            <site name="RL_j3_b0" size="0.003" class="closure" pos="7.50397106115e-18 -0.0106066017178 -0.0106066017178" quat="0.353553390593 -0.146446609407 -0.353553390593 -0.853553390593" />
            <site name="RL_j3_b1" size="0.003" class="closure" pos="6.37381674666e-18 0.0106066017178 0.0106066017178" quat="0.353553390593 -0.146446609407 -0.353553390593 -0.853553390593" />
          </body>
        </body>
        <body name="RL_link1" pos="0 0.0728 6.0240729252e-18" quat="0.232605957689 -0.232605957689 0.667753299092 0.667753299092">
          <joint name="RL_motor_b" type="hinge" axis="0 0 1" range="-1.67377075266 3.21882347299" limited="true" damping="0.02" armature="0.005" />
          <inertial pos="4.97755891146e-18 -0.0234114798846 0.049688740568" mass="0.022024319" fullinertia="9.44413977842e-06 1.56605831494e-06 8.68253149884e-06 -6.54425890559e-22 -2.03283342312e-22 -1.92620214241e-06" />
          <geom name="RL_link1_visual0" type="mesh" class="visual" mesh="link1_visual0" />
          <geom name="RL_link1_collision0" type="capsule" class="collision" size="0.008 0.011705419321" pos="5.91341161246e-18 -0.011480502971 0.0577163859753" quat="0.448583793171 0.546600933501 -0.546600933501 0.448583793171" contype="8" conaffinity="55" friction="1 0.005 0.0001" />
          <geom name="RL_link1_collision1" type="capsule" class="collision" size="0.008 0.011705419321" pos="4.19000471397e-18 -0.0326937064065 0.0489295894109" quat="0.333327829239 0.623612506493 -0.623612506493 0.333327829239" contype="8" conaffinity="55" friction="1 0.005 0.0001" />
          <body name="RL_link2" pos="1.56753071586e-18 -3.85737315281e-19 0" quat="0.797175191421 0.330200775874 0.193427136201 -0.466974415547">
            <joint name="RL_j2" type="hinge" axis="0 0 1" range="-1.77063649564 0.516424026939" limited="true" damping="0.002" armature="0.0001" />
            <inertial pos="0.104826723622 0.019712469516 0.043384878373" mass="0.085591871" fullinertia="9.93605609777e-05 0.000868630455676 0.000820124315354 0.000108835425654 0.000225021295527 -2.80572981126e-05" />
            <geom name="RL_link2_visual0" type="mesh" class="visual" mesh="link2_visual0" />
            <geom name="RL_link2_collision0" type="capsule" class="collision" size="0.008 0.0140439165006" pos="5.49096351866e-19 0.013774066583 0.0692469089" quat="0.448583793171 -0.546600933501 0.546600933501 0.448583793171" contype="8" conaffinity="55" friction="1 0.005 0.0001" />
            <geom name="RL_link2_collision1" type="capsule" class="collision" size="0.008 0.0140439165006" pos="2.42266201493e-18 0.039225222974 0.0587046947447" quat="0.333327829239 -0.623612506493 0.623612506493 0.333327829239" contype="8" conaffinity="55" friction="1 0.005 0.0001" />
            <geom name="RL_link2_collision2" type="capsule" class="collision" size="0.008 0.0158276646646" pos="1.8842949034e-18 0.0336051182062 0.0811299321385" quat="0.693519922661 -0.137949689641 0.137949689641 0.693519922661" contype="8" conaffinity="55" friction="1 0.005 0.0001" />
            <geom name="RL_link2_collision3" type="capsule" class="collision" size="0.008 0.00525" pos="2.22392013463e-18 0.0376530152264 0.0909024200239" quat="0.137949689641 0.693519922661 -0.693519922661 0.137949689641" contype="8" conaffinity="55" friction="1 0.005 0.0001" />
            <geom name="RL_link2_collision4" type="capsule" class="collision" size="0.008 0.123460380729" pos="0.115390246402 0.0188426137135 0.0454900935776" quat="0.0556511862066 0.814074122827 -0.039426874639 0.576742394465" contype="8" conaffinity="55" friction="1 0.005 0.0001" />
            <geom name="RL_foot" type="sphere" class="foot" size="0.015" pos="0.2448 0 0" contype="8" conaffinity="55" friction="1 0.005 0.0001" />
            <site name="RL_foot" size="0.015" class="foot" pos="0.2448 0 -6.93889390391e-18" quat="0.382683432365 0.923879532511 -0 0" />
            <site name="RL_j3_a0" size="0.003" class="closure" pos="6.87762977095e-19 0.0106066017178 0.0106066017178" quat="0.382683432365 0.923879532511 -0 0" />
            <site name="RL_j3_a1" size="0.003" class="closure" pos="-6.87762977095e-19 -0.0106066017178 -0.0106066017178" quat="0.382683432365 0.923879532511 -0 0" />
          </body>
        </body>
      </body>
      <body name="RR_hip" pos="-0.15 -0.06 0" quat="0.400258937805 0.916402085717 0 0">
        <joint name="RR_hip" type="hinge" axis="-1 -0 0" range="-0.6 0.6" limited="true" damping="0.02" armature="0.005" />
        <inertial pos="0 0.0940377088019 -0.000299197392064" mass="0.478" fullinertia="0.000228217665962 0.000209004613343 0.000266909188744 -7.17966922302e-23 2.0886310467e-22 -4.91595111835e-06" />
        <geom name="RR_hip_visual0" type="mesh" class="visual" mesh="hip_visual0_mirror" />
        <geom name="RR_hip_visual1" type="mesh" class="visual" mesh="hip_visual1_mirror" />
        <geom name="RR_hip_collision0" type="box" class="collision" size="0.0179573732508 0.0179735319632 0.0697907249038" pos="0.00079414222602 0.0487521807721 -0.000388519503405" quat="0.660019686003 0.666762154613 -0.241506332686 0.247945426527" contype="16" conaffinity="47" friction="1 0.005 0.0001" />
        <geom name="RR_hip_collision1" type="box" class="collision" size="0.0285 0.017 0.02325" pos="0 0.0963 0" contype="16" conaffinity="47" friction="1 0.005 0.0001" />
        <body name="RR_link4" pos="0 0.0728 -6.0240729252e-18" quat="0.527909159521 0.527909159521 0.470438007918 -0.470438007918">
          <joint name="RR_motor_a" type="hinge" axis="-0 -0 1" range="-1.2773628463 1.29917946195" limited="true" damping="0.02" armature="0.005" />
          <inertial pos="-6.70061274567e-18 -0.0171312508682 -0.0693492727496" mass="0.023810636" fullinertia="1.31276075444e-05 3.24083956195e-06 1.07666461549e-05 -1.94686728333e-21 8.48684548841e-22 4.69518456321e-06" />
          <geom name="RR_link4_visual0" type="mesh" class="visual" mesh="link4_visual0_mirror" />
          <geom name="RR_link4_collision0" type="capsule" class="collision" size="0.008 0.0140439165006" pos="-1.09573515205e-17 -0.039225222974 -0.0587046947447" quat="0.623612506493 0.333327829239 -0.333327829239 0.623612506493" contype="16" conaffinity="47" friction="1 0.005 0.0001" />
          <geom name="RR_link4_collision1" type="capsule" class="collision" size="0.008 0.0140439165006" pos="-6.09964895116e-18 -0.013774066583 -0.0692469089" quat="0.546600933501 0.448583793171 -0.448583793171 0.546600933501" contype="16" conaffinity="47" friction="1 0.005 0.0001" />
          <body name="RR_link3" pos="-1.31968184106e-18 2.08950675909e-19 0" quat="0.330200775874 0.797175191421 0.466974415547 -0.193427136201">
            <joint name="RR_j4" type="hinge" axis="-0 -0 1" range="-1.77063649564 0.516424026939" limited="true" damping="0.002" armature="0.0001" />
            <inertial pos="9.64678486473e-18 -0.0162945387984 0.0553779161985" mass="0.018703919" fullinertia="7.39413415873e-06 1.52796854792e-06 6.39278973007e-06 -1.40505549617e-22 -9.04905427965e-23 -2.2396124002e-06" />
            <geom name="RR_link3_visual0" type="mesh" class="visual" mesh="link3_visual0_mirror" />
            <geom name="RR_link3_collision0" type="capsule" class="collision" size="0.008 0.011705419321" pos="9.46774637268e-18 -0.0326937064065 0.0489295894109" quat="0.333327829239 0.623612506493 -0.623612506493 0.333327829239" contype="16" conaffinity="47" friction="1 0.005 0.0001" />
            <geom name="RR_link3_collision1" type="capsule" class="collision" size="0.008 0.011705419321" pos="9.79189493747e-18 -0.011480502971 0.0577163859753" quat="0.448583793171 0.546600933501 -0.546600933501 0.448583793171" contype="16" conaffinity="47" friction="1 0.005 0.0001" />
            <site name="RR_j3_b0" size="0.003" class="closure" pos="6.37381674666e-18 0.0106066017178 -0.0106066017178" quat="0.353553390593 0.146446609407 0.353553390593 -0.853553390593" />
            <site name="RR_j3_b1" size="0.003" class="closure" pos="7.50397106115e-18 -0.0106066017178 0.0106066017178" quat="0.353553390593 0.146446609407 0.353553390593 -0.853553390593" />
          </body>
        </body>
        <body name="RR_link1" pos="0 0.0728 -6.0240729252e-18" quat="0.232605957689 0.232605957689 -0.667753299092 0.667753299092">
          <joint name="RR_motor_b" type="hinge" axis="-0 -0 1" range="-1.67377075266 3.21882347299" limited="true" damping="0.02" armature="0.005" />
          <inertial pos="4.97755891146e-18 -0.0234114798846 -0.049688740568" mass="0.022024319" fullinertia="9.44413977842e-06 1.56605831494e-06 8.68253149884e-06 -6.54425890559e-22 2.03283342312e-22 1.92620214241e-06" />
          <geom name="RR_link1_visual0" type="mesh" class="visual" mesh="link1_visual0_mirror" />
          <geom name="RR_link1_collision0" type="capsule" class="collision" size="0.008 0.011705419321" pos="5.91341161246e-18 -0.011480502971 -0.0577163859753" quat="0.448583793171 -0.546600933501 0.546600933501 0.448583793171" contype="16" conaffinity="47" friction="1 0.005 0.0001" />
          <geom name="RR_link1_collision1" type="capsule" class="collision" size="0.008 0.011705419321" pos="4.19000471397e-18 -0.0326937064065 -0.0489295894109" quat="0.333327829239 -0.623612506493 0.623612506493 0.333327829239" contype="16" conaffinity="47" friction="1 0.005 0.0001" />
          <body name="RR_link2" pos="1.56753071586e-18 -3.85737315281e-19 0" quat="0.797175191421 -0.330200775874 -0.193427136201 -0.466974415547">
            <joint name="RR_j2" type="hinge" axis="-0 -0 1" range="-1.77063649564 0.516424026939" limited="true" damping="0.002" armature="0.0001" />
            <inertial pos="0.104826723622 0.019712469516 -0.043384878373" mass="0.085591871" fullinertia="9.93605609777e-05 0.000868630455676 0.000820124315354 0.000108835425654 -0.000225021295527 2.80572981126e-05" />
            <geom name="RR_link2_visual0" type="mesh" class="visual" mesh="link2_visual0_mirror" />
            <geom name="RR_link2_collision0" type="capsule" class="collision" size="0.008 0.0140439165006" pos="5.49096351866e-19 0.013774066583 -0.0692469089" quat="0.448583793171 0.546600933501 -0.546600933501 0.448583793171" contype="16" conaffinity="47" friction="1 0.005 0.0001" />
            <geom name="RR_link2_collision1" type="capsule" class="collision" size="0.008 0.0140439165006" pos="2.42266201493e-18 0.039225222974 -0.0587046947447" quat="0.333327829239 0.623612506493 -0.623612506493 0.333327829239" contype="16" conaffinity="47" friction="1 0.005 0.0001" />
            <geom name="RR_link2_collision2" type="capsule" class="collision" size="0.008 0.0158276646646" pos="1.8842949034e-18 0.0336051182062 -0.0811299321385" quat="0.693519922661 0.137949689641 -0.137949689641 0.693519922661" contype="16" conaffinity="47" friction="1 0.005 0.0001" />
            <geom name="RR_link2_collision3" type="capsule" class="collision" size="0.008 0.00525" pos="2.22392013463e-18 0.0376530152264 -0.0909024200239" quat="0.137949689641 -0.693519922661 0.693519922661 0.137949689641" contype="16" conaffinity="47" friction="1 0.005 0.0001" />
            <geom name="RR_link2_collision4" type="capsule" class="collision" size="0.008 0.123460380729" pos="0.115390246402 0.0188426137135 -0.0454900935776" quat="0.0556511862066 -0.814074122827 0.039426874639 0.576742394465" contype="16" conaffinity="47" friction="1 0.005 0.0001" />
            <geom name="RR_foot" type="sphere" class="foot" size="0.015" pos="0.2448 0 0" contype="16" conaffinity="47" friction="1 0.005 0.0001" />
            <site name="RR_foot" size="0.015" class="foot" pos="0.2448 0 6.93889390391e-18" quat="0.382683432365 -0.923879532511 0 0" />
            <site name="RR_j3_a0" size="0.003" class="closure" pos="-6.87762977095e-19 -0.0106066017178 0.0106066017178" quat="0.382683432365 -0.923879532511 0 0" />
            <site name="RR_j3_a1" size="0.003" class="closure" pos="6.87762977095e-19 0.0106066017178 -0.0106066017178" quat="0.382683432365 -0.923879532511 0 0" />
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
  <equality>
    <connect name="FL_j3_0" site1="FL_j3_a0" site2="FL_j3_b0" solref="0.01 1" solimp="0.999 0.9999 0.001 0.5 2" />
    <connect name="FL_j3_1" site1="FL_j3_a1" site2="FL_j3_b1" solref="0.01 1" solimp="0.999 0.9999 0.001 0.5 2" />
    <connect name="FR_j3_0" site1="FR_j3_a0" site2="FR_j3_b0" solref="0.01 1" solimp="0.999 0.9999 0.001 0.5 2" />
    <connect name="FR_j3_1" site1="FR_j3_a1" site2="FR_j3_b1" solref="0.01 1" solimp="0.999 0.9999 0.001 0.5 2" />
    <connect name="RL_j3_0" site1="RL_j3_a0" site2="RL_j3_b0" solref="0.01 1" solimp="0.999 0.9999 0.001 0.5 2" />
    <connect name="RL_j3_1" site1="RL_j3_a1" site2="RL_j3_b1" solref="0.01 1" solimp="0.999 0.9999 0.001 0.5 2" />
    <connect name="RR_j3_0" site1="RR_j3_a0" site2="RR_j3_b0" solref="0.01 1" solimp="0.999 0.9999 0.001 0.5 2" />
    <connect name="RR_j3_1" site1="RR_j3_a1" site2="RR_j3_b1" solref="0.01 1" solimp="0.999 0.9999 0.001 0.5 2" />
  </equality>
  <actuator>
    <position name="FL_hip" joint="FL_hip" kp="20" kv="0.5" forcerange="-6.9 6.9" forcelimited="true" user="6.9 7.53982236862" ctrlrange="-0.6 0.6" ctrllimited="true" />
    <position name="FL_motor_a" joint="FL_motor_a" kp="20" kv="0.5" forcerange="-6.9 6.9" forcelimited="true" user="6.9 7.53982236862" ctrlrange="-1.2773628463 1.29917946195" ctrllimited="true" />
    <position name="FL_motor_b" joint="FL_motor_b" kp="20" kv="0.5" forcerange="-6.9 6.9" forcelimited="true" user="6.9 7.53982236862" ctrlrange="-1.67377075266 3.21882347299" ctrllimited="true" />
    <position name="FR_hip" joint="FR_hip" kp="20" kv="0.5" forcerange="-6.9 6.9" forcelimited="true" user="6.9 7.53982236862" ctrlrange="-0.6 0.6" ctrllimited="true" />
    <position name="FR_motor_a" joint="FR_motor_a" kp="20" kv="0.5" forcerange="-6.9 6.9" forcelimited="true" user="6.9 7.53982236862" ctrlrange="-1.2773628463 1.29917946195" ctrllimited="true" />
    <position name="FR_motor_b" joint="FR_motor_b" kp="20" kv="0.5" forcerange="-6.9 6.9" forcelimited="true" user="6.9 7.53982236862" ctrlrange="-1.67377075266 3.21882347299" ctrllimited="true" />
    <position name="RL_hip" joint="RL_hip" kp="20" kv="0.5" forcerange="-6.9 6.9" forcelimited="true" user="6.9 7.53982236862" ctrlrange="-0.6 0.6" ctrllimited="true" />
    <position name="RL_motor_a" joint="RL_motor_a" kp="20" kv="0.5" forcerange="-6.9 6.9" forcelimited="true" user="6.9 7.53982236862" ctrlrange="-1.2773628463 1.29917946195" ctrllimited="true" />
    <position name="RL_motor_b" joint="RL_motor_b" kp="20" kv="0.5" forcerange="-6.9 6.9" forcelimited="true" user="6.9 7.53982236862" ctrlrange="-1.67377075266 3.21882347299" ctrllimited="true" />
    <position name="RR_hip" joint="RR_hip" kp="20" kv="0.5" forcerange="-6.9 6.9" forcelimited="true" user="6.9 7.53982236862" ctrlrange="-0.6 0.6" ctrllimited="true" />
    <position name="RR_motor_a" joint="RR_motor_a" kp="20" kv="0.5" forcerange="-6.9 6.9" forcelimited="true" user="6.9 7.53982236862" ctrlrange="-1.2773628463 1.29917946195" ctrllimited="true" />
    <position name="RR_motor_b" joint="RR_motor_b" kp="20" kv="0.5" forcerange="-6.9 6.9" forcelimited="true" user="6.9 7.53982236862" ctrlrange="-1.67377075266 3.21882347299" ctrllimited="true" />
  </actuator>
</mujoco>
