<!--
  Astribot S1, a mobile dual-arm robot, written from primitive geoms for astribot-gym.

  Kinematics, joint limits, efforts, link inertials and camera mounts come from the fact table
  shared/reference/s1_kinematics.json (compiled from Astribot's public URDF/MJCF, Apache-2.0 / BSD-3);
  no third-party XML or meshes are used. Body frames equal the URDF link frames (fixed links merged
  into their parents), so every joint turns about its body's local z (fingers slide along local x).
  Simplifications and measured properties are listed in README.md next to this file.

  Frames: world +x forward, +y left, +z up. At qpos0 (keyframe "home") the torso is upright, the head
  looks along +x and both arms hang straight, splayed 20 degrees outward.

  End-effector sites ee_left / ee_right sit at the grasp point, midway between the finger pads. Their axes:
    z: approach direction (from the wrist out through the fingertips),
    x: jaw axis (the line along which the fingers close; +x points at the "l" finger),
    y: z cross x (the side of the wrist that carries the wrist camera).

  Actuators, 25, in the project's DoF order: base_x, base_y, base_yaw, torso_1..4, head_1, head_2,
  arm_left_1..7, arm_right_1..7, gripper_left, gripper_right. Every one is a servo whose target is its
  activation, integrated from ctrl inside MuJoCo (intvelocity / integrator dynamics):
    ctrl = target velocity, act = servo target, force = kp (act - q) - kv qdot, clipped to the effort limit.
  The base servos act on planar world-frame slides (ctrl = world-frame velocity, |ctrl| <= 2 m/s); joint
  ctrl ranges are the joint velocity limits of the fact table, so servo targets never move faster than the
  real joints can. kv gives a damping ratio of about 1 for each joint's own inertia in the ready posture
  (MuJoCo's dampratio would use the much smaller inertia of a joint whose neighbours are free). Gripper
  act is the closure command (0 = open, 1 = closed), ctrl its rate (<= 15 /s), and one
  actuator drives both fingers through a tendon and an equality. Like a current-limited gripper motor, its
  servo aims 10 % past the stroke (target c x 1.1 x 45.5 mm; gain 500.5 = 1.1 x 45.5 mm x kp) against the
  fingers' stiff stop (solreflimit 4 ms: 0.4 mm under 42 N), so a closing command short of 1 still
  squeezes: on StoreCatFood's 8 mm seams (jaws stopped at 95.6 % of the stroke) 65 N at c = 1 and
  30 N at 0.93, where a servo aimed at the stroke itself gave 20 N and 0 below 0.956. Its kv (100 N s/m, damping ratio about 1.2
  on the fingers' 0.19 kg) keeps dt kv / m below 2, so the servo is stable even where its force is clipped
  (with kv 300 the clipped damping, no longer implicit, flipped the force between +-140 N every step). Gravity is compensated through the
  actuators (gravcomp + actuatorgravcomp), so it counts against the effort limits.

  Collision bits: robot geoms contype 1 / conaffinity 1; the base shell contype 4 / conaffinity 1, so it
  touches the arms, objects and furniture but never a floor declared with contype 2 / conaffinity 1.
-->
<mujoco model="astribot_s1">
  <compiler angle="radian" autolimits="true"/>

  <option timestep="0.002" integrator="implicitfast" cone="elliptic" impratio="10"/>

  <default>
    <default class="s1">
      <joint damping="0.5" armature="0.05" actuatorgravcomp="true"/>
      <geom contype="0" conaffinity="0" group="2" density="0"/>
      <site group="5" size="0.01" rgba="1 0.3 0.3 1"/>
      <default class="visual">
        <geom material="white"/>
        <default class="visual_dark">
          <geom material="dark"/>
        </default>
        <default class="visual_grey">
          <geom material="grey"/>
        </default>
      </default>
      <default class="collision">
        <geom group="3" contype="1" conaffinity="1" condim="3" friction="0.6 0.005 0.0001"
              solref="0.004 1" rgba="0.9 0.4 0.2 0.4"/>
        <default class="base_collision">
          <geom contype="4" conaffinity="1"/>
        </default>
        <default class="pad">
          <geom group="2" condim="6" friction="1.5 0.02 0.001" priority="1" solimp="0.95 0.99 0.001"
                rgba="0.15 0.15 0.17 1"/>
        </default>
      </default>
      <default class="base">
        <joint damping="0" armature="0"/>
        <default class="base_xy">
          <joint type="slide"/>
          <intvelocity kp="100000" kv="4000" ctrlrange="-2 2" forcerange="-2000 2000" actrange="-1000 1000"/>
        </default>
        <default class="base_yaw">
          <intvelocity kp="20000" kv="1000" ctrlrange="-2 2" forcerange="-1000 1000" actrange="-1000 1000"/>
        </default>
      </default>
      <default class="torso">
        <joint armature="0.5" damping="5"/>
        <intvelocity kp="60000" forcerange="-465 465" inheritrange="1"/>
      </default>
      <default class="head">
        <joint armature="0.01" damping="0.2"/>
        <intvelocity kp="100" kv="4" forcerange="-15 15" ctrlrange="-2 2" inheritrange="1"/>
      </default>
      <default class="shoulder">
        <joint armature="0.1" damping="1"/>
        <intvelocity kp="10000" kv="160" forcerange="-80 80" ctrlrange="-3 3" inheritrange="1"/>
        <default class="shoulder_roll">
          <intvelocity kp="5000" kv="80" forcerange="-40 40"/>
        </default>
      </default>
      <default class="elbow">
        <joint armature="0.05" damping="0.5"/>
        <intvelocity kp="5000" kv="70" forcerange="-45 45" ctrlrange="-5 5" inheritrange="1"/>
        <default class="forearm_roll">
          <intvelocity kp="2000" kv="21" forcerange="-20 20" ctrlrange="-10 10"/>
        </default>
      </default>
      <default class="wrist">
        <joint armature="0.02" damping="0.2"/>
        <intvelocity kp="1000" kv="11" forcerange="-20 20" ctrlrange="-5 5" inheritrange="1"/>
      </default>
      <default class="finger">
        <joint type="slide" range="0 0.0455" armature="0.01" damping="2" solreflimit="0.004 1"/>
      </default>
    </default>
  </default>

  <asset>
    <material name="white" rgba="0.92 0.92 0.9 1" specular="0.3" shininess="0.4"/>
    <material name="grey" rgba="0.55 0.56 0.58 1" specular="0.3" shininess="0.4"/>
    <material name="dark" rgba="0.12 0.12 0.13 1" specular="0.5" shininess="0.6"/>
    <material name="accent" rgba="0.15 0.45 0.85 1"/>
  </asset>

  <worldbody>
    <body name="base" childclass="s1" pos="0 0 0.095" gravcomp="1">
      <joint name="base_x" class="base_xy" axis="1 0 0"/>
      <joint name="base_y" class="base_xy" axis="0 1 0"/>
      <joint name="base_yaw" class="base" axis="0 0 1"/>
      <!-- torso_base + 4 wheels (URDF) + an 8 kg battery pack: the paper's 90 kg includes the battery. -->
      <inertial pos="-0.0492143 0.00543402 0.0219235" mass="47.2478"
                fullinertia="1.27715 1.49372 1.89254 0.0195218 -0.0270495 -0.00585516"/>
      <camera name="follow" mode="trackcom" pos="2.4 -2.4 1.9" xyaxes="0.7071 0.7071 0 -0.3 0.3 0.905"/>
      <!-- teleoperation's third-person view: behind and above the base, turning with it -->
      <camera name="behind" pos="-1.6 0 1.7" xyaxes="0 -1 0 0.6 0 0.8" fovy="60"/>
      <geom class="visual" type="box" size="0.275 0.255 0.06" pos="0 0 0.03"/>
      <geom class="visual_grey" type="box" size="0.22 0.2 0.016" pos="0 0 0.104"/>
      <geom class="visual_dark" type="box" size="0.28 0.26 0.012" pos="0 0 -0.03"/>
      <geom class="visual_dark" type="cylinder" size="0.08 0.025"
            fromto="0.1986 -0.1986 -0.015 0.2341 -0.2341 -0.015"/>
      <geom class="visual_dark" type="cylinder" size="0.08 0.025"
            fromto="0.1986 0.1986 -0.015 0.2341 0.2341 -0.015"/>
      <geom class="visual_dark" type="cylinder" size="0.08 0.025"
            fromto="-0.1986 -0.1936 -0.015 -0.2341 -0.2291 -0.015"/>
      <geom class="visual_dark" type="cylinder" size="0.08 0.025"
            fromto="-0.1986 0.1936 -0.015 -0.2341 0.2291 -0.015"/>
      <geom class="visual_dark" type="cylinder" size="0.04 0.03" pos="0.17393 0.16893 0.073397"/>
      <geom class="visual_dark" type="cylinder" size="0.04 0.03" pos="-0.17959 -0.17459 0.157397"/>
      <geom name="base_shell" class="base_collision" type="box" size="0.28 0.27 0.095" pos="0 0 0.02"/>
      <!-- on the floor under the base's centre: where the wheels' ground reaction is measured (tip monitor) -->
      <site name="base_ground" pos="0 0 -0.095"/>

      <body name="torso_link_1" pos="0 0 0.12" quat="0.5 -0.5 0.5 0.5" gravcomp="1">
        <joint name="torso_1" class="torso" range="0 1.5"/>
        <inertial pos="-0.078229 0.033333 0" mass="9.2571"
                  fullinertia="0.386957 0.1483 0.374664 0.0513559 0 0"/>
        <geom class="visual" type="box" size="0.19 0.065 0.085" pos="-0.19 0 0"/>
        <geom class="visual_grey" type="cylinder" size="0.085 0.1" fromto="0 0 -0.1 0 0 0.1"/>
        <geom class="visual_grey" type="cylinder" size="0.075 0.095" fromto="-0.38 0 -0.095 -0.38 0 0.095"/>
        <geom name="shank" class="collision" type="capsule" size="0.085" fromto="-0.02 0 0 -0.36 0 0"/>

        <body name="torso_link_2" pos="-0.38 0 0" gravcomp="1">
          <joint name="torso_2" class="torso" range="-2.35 0"/>
          <inertial pos="-0.23187 0.033333 0" mass="5.6183"
                    fullinertia="0.0082545 0.012677 0.017512 0.0011523 0.00035614 -5.8287e-05"/>
          <geom class="visual" type="box" size="0.195 0.06 0.08" pos="-0.195 0 0"/>
          <geom name="thigh" class="collision" type="capsule" size="0.08" fromto="-0.03 0 0 -0.36 0 0"/>

          <body name="torso_link_3" pos="-0.39 0 0" gravcomp="1">
            <joint name="torso_3" class="torso" range="0 2.4"/>
            <inertial pos="0.133333 -0.086872 0" mass="0.49013"
                      fullinertia="0.00022212 0.00036522 0.00038039 -2.6767e-07 4.3987e-07 3.8834e-07"/>
            <geom class="visual_grey" type="cylinder" size="0.075 0.09" fromto="0 0 -0.09 0 0 0.09"/>
            <geom name="hip" class="collision" type="capsule" size="0.075" fromto="0 0 -0.06 0 0 0.06"/>

            <body name="torso_link_4" quat="0.5 0.5 -0.5 -0.5" gravcomp="1">
              <joint name="torso_4" class="torso" range="-1.58 1.58"/>
              <inertial pos="0.00476227 -4.56967e-05 0.242913" mass="11.7741"
                        fullinertia="0.0165768 0.0149044 0.0110629 -9.94098e-06 -0.00010001 9.86752e-07"/>
              <geom class="visual" type="box" size="0.1 0.13 0.05" pos="0 0 0.06"/>
              <geom class="visual" type="box" size="0.11 0.12 0.13" pos="0 0 0.23"/>
              <geom class="visual_grey" type="capsule" size="0.05" fromto="0 -0.1 0.37 0 0.1 0.37"/>
              <geom class="visual_dark" type="cylinder" size="0.035 0.05" pos="0 0 0.41"/>
              <geom class="visual_dark" type="box" size="0.005 0.05 0.03" pos="0.11 0 0.26"/>
              <geom name="chest" class="collision" type="box" size="0.11 0.125 0.19" pos="0 0 0.19"/>
              <camera name="chest" pos="0.116 0 0.26" xyaxes="0 -1 0 0.5 0 0.866" fovy="60"/>

              <body name="head_link_1" pos="0 0 0.46765" gravcomp="1">
                <joint name="head_1" class="head" range="-1.6 1.6"/>
                <inertial pos="0.0744479 0.0340434 -0.148896" mass="0.18685"
                          fullinertia="4.567e-05 4.789e-05 3.779e-05 3e-08 4e-08 -9.1e-07"/>
                <geom class="visual_dark" type="cylinder" size="0.03 0.02"/>
                <geom name="neck" class="collision" type="capsule" size="0.035" fromto="0 0 -0.08 0 0 0"/>
                <body name="head_link_2" quat="0.7071068 -0.7071068 0 0" gravcomp="1">
                  <joint name="head_2" class="head" range="-1 1"/>
                  <inertial pos="0.0211928 -0.198257 -0.00084482" mass="0.871"
                            fullinertia="0.0055566 0.00151908 0.00544493 -0.000416 -3.6e-07 -0.00012043"/>
                  <geom class="visual" type="ellipsoid" size="0.075 0.11 0.1" pos="-0.02 -0.15 0"/>
                  <geom class="visual_dark" type="box" size="0.006 0.04 0.075" pos="0.05 -0.17 0"/>
                  <geom name="head" class="collision" type="sphere" size="0.1" pos="-0.015 -0.15 0"/>
                  <camera name="head" pos="0.0603 -0.2139 -0.0277" xyaxes="0 0 -1 0 -1 0" fovy="51.4"/>
                </body>
              </body>

              <body name="arm_left_link_1" pos="0 0.150002 0.399354"
                    quat="0.5792281 -0.4055796 -0.4055796 -0.5792281" gravcomp="1">
                <joint name="arm_left_1" class="shoulder" range="-3.087 1.517"/>
                <inertial pos="-0.0545455 -0.0306519 -0.0291245" mass="0.659304"
                          fullinertia="0.00064791 0.00065264 0.00050137 1.49e-06 1.33e-06 1.6e-06"/>
                <geom class="visual_grey" type="cylinder" size="0.04 0.045" pos="0 0 -0.045"/>
                <geom name="left_shoulder_housing" class="collision" type="capsule" size="0.04"
                      fromto="0 0 -0.08 0 0 -0.03"/>
                <body name="arm_left_link_2" quat="0.7071068 0.7071068 0 0" gravcomp="1">
                  <joint name="arm_left_2" class="shoulder" range="-1.517 0.55"/>
                  <inertial pos="-0.0727273 0.00957826 0.0542806" mass="1.60392"
                            fullinertia="0.00360751 0.00283747 0.00172927 -9.193e-05 7.764e-05 0.00054945"/>
                  <geom class="visual" type="capsule" size="0.05" fromto="0 -0.02 0 0 0.05 0"/>
                  <geom name="left_shoulder" class="collision" type="sphere" size="0.055" pos="0 0.02 0"/>
                  <body name="arm_left_link_3" pos="0 0.05 0" quat="0.5 0.5 -0.5 -0.5" gravcomp="1">
                    <joint name="arm_left_3" class="shoulder_roll" range="-3.08 1.517"/>
                    <inertial pos="-0.0054798 0.00064517 0.0858537" mass="2.21205"
                              fullinertia="0.0175218 0.0178467 0.0021843 2.336e-05 0.00144018 -3.027e-05"/>
                    <geom class="visual" type="capsule" size="0.046" fromto="0 0 0.06 0.015 0 0.29"/>
                    <geom class="visual_grey" type="cylinder" size="0.035 0.006" pos="0 0 0.05"/>
                    <geom name="left_upper_arm" class="collision" type="capsule" size="0.05"
                          fromto="0 0 0.07 0.02 0 0.3"/>
                    <body name="arm_left_link_4" pos="0.03 0 0.309" quat="0.7071068 -0.7071068 0 0" gravcomp="1">
                      <joint name="arm_left_4" class="elbow" range="0 2.55"/>
                      <inertial pos="0.0157758 -0.111111 0.0151356" mass="0.329291"
                                fullinertia="0.00047693 0.00036801 0.00050082 6.35e-06 1.35e-06 7.05e-06"/>
                      <geom class="visual_grey" type="cylinder" size="0.042 0.032"/>
                      <geom name="left_elbow" class="collision" type="sphere" size="0.045"/>
                      <body name="arm_left_link_5" quat="0.7071068 0.7071068 0 0" gravcomp="1">
                        <joint name="arm_left_5" class="forearm_roll" range="-2.37 2.37"/>
                        <inertial pos="-0.00984351 0.00748991 0.136847" mass="1.11677"
                                  fullinertia="0.00454092 0.00438922 0.00079442 1.58e-06 -5.91e-06 -4.927e-05"/>
                        <geom class="visual" type="capsule" size="0.038" fromto="0 0 0.03 0 0 0.235"/>
                        <geom name="left_forearm" class="collision" type="capsule" size="0.04"
                              fromto="0 0 0.04 0 0 0.235"/>
                        <body name="arm_left_link_6" pos="0 0 0.277" quat="0.7071068 -0.7071068 0 0" gravcomp="1">
                          <joint name="arm_left_6" class="wrist" range="-0.78 0.78"/>
                          <inertial pos="0.010363 -0.00408524 -0.0404713" mass="0.202188"
                                    fullinertia="0.00016474 0.00015608 8.555e-05 7e-08 2.5e-07 1.8e-07"/>
                          <geom class="visual_grey" type="cylinder" size="0.033 0.026"/>
                          <geom name="left_wrist" class="collision" type="sphere" size="0.035"/>
                          <body name="arm_left_link_7" quat="0.7071068 0 0.7071068 0" gravcomp="1">
                            <joint name="arm_left_7" class="wrist" range="-1.55 1.55"/>
                            <!-- link_7 + gripper base (URDF), merged -->
                            <inertial pos="0.00290274 -0.0754563 0.00253781" mass="0.991721"
                                      fullinertia="0.000215401 0.000221397 0.000152419 4.41551e-07 -1.79936e-06 -5.89512e-06"/>
                            <geom class="visual_grey" type="box" size="0.024 0.024 0.04" pos="0 -0.021 0"/>
                            <geom class="visual" type="box" size="0.0405 0.022 0.031" pos="0 -0.067 0"/>
                            <geom class="visual" type="box" size="0.035 0.02 0.016" pos="0 -0.109 0"/>
                            <geom class="visual_dark" type="box" size="0.014 0.01 0.012" pos="0.0114 -0.078 0.044"/>
                            <geom name="left_hand" class="collision" type="box" size="0.0405 0.045 0.031"
                                  pos="0 -0.064 0"/>
                            <camera name="left_wrist" pos="0.0114 -0.0911 0.0443" xyaxes="-1 0 0 0 -0.1736 0.9848" fovy="57"/>
                            <site name="ee_left" pos="0 -0.187 0" quat="0.7071068 0.7071068 0 0"/>
                            <body name="gripper_left_finger_l" pos="0.0475 -0.129 0" gravcomp="1">
                              <joint name="gripper_left_l" class="finger" axis="-1 0 0"/>
                              <inertial pos="0.008 -0.045 0" mass="0.084" diaginertia="6e-05 1.5e-05 6e-05"/>
                              <geom class="visual" type="box" size="0.006 0.043 0.013" pos="0.014 -0.043 0"/>
                              <geom name="left_pad_l" class="pad" type="box" size="0.004 0.028 0.0125"
                                    pos="0.004 -0.058 0"/>
                              <geom name="left_finger_l" class="collision" type="box" size="0.006 0.043 0.013" pos="0.014 -0.043 0"/>
                            </body>
                            <body name="gripper_left_finger_r" pos="-0.0475 -0.129 0" gravcomp="1">
                              <joint name="gripper_left_r" class="finger" axis="1 0 0"/>
                              <inertial pos="-0.008 -0.045 0" mass="0.084" diaginertia="6e-05 1.5e-05 6e-05"/>
                              <geom class="visual" type="box" size="0.006 0.043 0.013" pos="-0.014 -0.043 0"/>
                              <geom name="left_pad_r" class="pad" type="box" size="0.004 0.028 0.0125"
                                    pos="-0.004 -0.058 0"/>
                              <geom name="left_finger_r" class="collision" type="box" size="0.006 0.043 0.013" pos="-0.014 -0.043 0"/>
                            </body>
                          </body>
                        </body>
                      </body>
                    </body>
                  </body>
                </body>
              </body>

              <body name="arm_right_link_1" pos="0 -0.150002 0.399354"
                    quat="0.5792281 0.4055796 -0.4055796 0.5792281" gravcomp="1">
                <joint name="arm_right_1" class="shoulder" range="-1.517 3.087"/>
                <inertial pos="-0.0545455 -0.0306519 -0.0291245" mass="0.659304"
                          fullinertia="0.00064791 0.00065264 0.00050137 1.49e-06 1.33e-06 1.6e-06"/>
                <geom class="visual_grey" type="cylinder" size="0.04 0.045" pos="0 0 -0.045"/>
                <geom name="right_shoulder_housing" class="collision" type="capsule" size="0.04"
                      fromto="0 0 -0.08 0 0 -0.03"/>
                <body name="arm_right_link_2" quat="0.7071068 0.7071068 0 0" gravcomp="1">
                  <joint name="arm_right_2" class="shoulder" range="-1.517 0.55"/>
                  <inertial pos="-0.0727273 0.00957826 -0.0542806" mass="1.60392"
                            fullinertia="0.00394196 0.00316298 0.00177295 -8.846e-05 -3.742e-05 -0.0007079"/>
                  <geom class="visual" type="capsule" size="0.05" fromto="0 -0.02 0 0 0.05 0"/>
                  <geom name="right_shoulder" class="collision" type="sphere" size="0.055" pos="0 0.02 0"/>
                  <body name="arm_right_link_3" pos="0 0.05 0" quat="0.5 0.5 -0.5 -0.5" gravcomp="1">
                    <joint name="arm_right_3" class="shoulder_roll" range="-1.517 3.08"/>
                    <inertial pos="-0.0054798 0.00064517 0.0858537" mass="2.21205"
                              fullinertia="0.0175218 0.0178467 0.0021843 2.336e-05 0.00144018 -3.027e-05"/>
                    <geom class="visual" type="capsule" size="0.046" fromto="0 0 0.06 0.015 0 0.29"/>
                    <geom class="visual_grey" type="cylinder" size="0.035 0.006" pos="0 0 0.05"/>
                    <geom name="right_upper_arm" class="collision" type="capsule" size="0.05"
                          fromto="0 0 0.07 0.02 0 0.3"/>
                    <body name="arm_right_link_4" pos="0.03 0 0.309" quat="0.7071068 -0.7071068 0 0" gravcomp="1">
                      <joint name="arm_right_4" class="elbow" range="0 2.55"/>
                      <inertial pos="0.0157758 -0.111111 0.0151356" mass="0.329291"
                                fullinertia="0.00047693 0.00036801 0.00050082 6.35e-06 1.35e-06 7.05e-06"/>
                      <geom class="visual_grey" type="cylinder" size="0.042 0.032"/>
                      <geom name="right_elbow" class="collision" type="sphere" size="0.045"/>
                      <body name="arm_right_link_5" quat="0.7071068 0.7071068 0 0" gravcomp="1">
                        <joint name="arm_right_5" class="forearm_roll" range="-2.37 2.37"/>
                        <inertial pos="-0.00984351 0.00748991 0.136847" mass="1.11677"
                                  fullinertia="0.00454092 0.00438922 0.00079442 1.58e-06 -5.91e-06 -4.927e-05"/>
                        <geom class="visual" type="capsule" size="0.038" fromto="0 0 0.03 0 0 0.235"/>
                        <geom name="right_forearm" class="collision" type="capsule" size="0.04"
                              fromto="0 0 0.04 0 0 0.235"/>
                        <body name="arm_right_link_6" pos="0 0 0.277" quat="0.7071068 -0.7071068 0 0" gravcomp="1">
                          <joint name="arm_right_6" class="wrist" range="-0.78 0.78"/>
                          <inertial pos="0.010363 -0.00408524 -0.0404713" mass="0.202188"
                                    fullinertia="0.00016474 0.00015608 8.555e-05 7e-08 2.5e-07 1.8e-07"/>
                          <geom class="visual_grey" type="cylinder" size="0.033 0.026"/>
                          <geom name="right_wrist" class="collision" type="sphere" size="0.035"/>
                          <body name="arm_right_link_7" quat="0.7071068 0 0.7071068 0" gravcomp="1">
                            <joint name="arm_right_7" class="wrist" range="-1.55 1.55"/>
                            <inertial pos="0.00290274 -0.0754563 0.00253781" mass="0.991721"
                                      fullinertia="0.000215401 0.000221397 0.000152419 4.41551e-07 -1.79936e-06 -5.89512e-06"/>
                            <geom class="visual_grey" type="box" size="0.024 0.024 0.04" pos="0 -0.021 0"/>
                            <geom class="visual" type="box" size="0.0405 0.022 0.031" pos="0 -0.067 0"/>
                            <geom class="visual" type="box" size="0.035 0.02 0.016" pos="0 -0.109 0"/>
                            <geom class="visual_dark" type="box" size="0.014 0.01 0.012" pos="0.0077 -0.078 0.0432"/>
                            <geom name="right_hand" class="collision" type="box" size="0.0405 0.045 0.031"
                                  pos="0 -0.064 0"/>
                            <camera name="right_wrist" pos="0.0077 -0.0941 0.0432" xyaxes="-1 0 0 0 -0.1736 0.9848" fovy="57"/>
                            <site name="ee_right" pos="0 -0.187 0" quat="0.7071068 0.7071068 0 0"/>
                            <body name="gripper_right_finger_l" pos="0.0475 -0.129 0" gravcomp="1">
                              <joint name="gripper_right_l" class="finger" axis="-1 0 0"/>
                              <inertial pos="0.008 -0.045 0" mass="0.084" diaginertia="6e-05 1.5e-05 6e-05"/>
                              <geom class="visual" type="box" size="0.006 0.043 0.013" pos="0.014 -0.043 0"/>
                              <geom name="right_pad_l" class="pad" type="box" size="0.004 0.028 0.0125"
                                    pos="0.004 -0.058 0"/>
                              <geom name="right_finger_l" class="collision" type="box" size="0.006 0.043 0.013" pos="0.014 -0.043 0"/>
                            </body>
                            <body name="gripper_right_finger_r" pos="-0.0475 -0.129 0" gravcomp="1">
                              <joint name="gripper_right_r" class="finger" axis="1 0 0"/>
                              <inertial pos="-0.008 -0.045 0" mass="0.084" diaginertia="6e-05 1.5e-05 6e-05"/>
                              <geom class="visual" type="box" size="0.006 0.043 0.013" pos="-0.014 -0.043 0"/>
                              <geom name="right_pad_r" class="pad" type="box" size="0.004 0.028 0.0125"
                                    pos="-0.004 -0.058 0"/>
                              <geom name="right_finger_r" class="collision" type="box" size="0.006 0.043 0.013" pos="-0.014 -0.043 0"/>
                            </body>
                          </body>
                        </body>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <exclude body1="torso_link_2" body2="torso_link_4"/>
    <exclude body1="torso_link_4" body2="arm_left_link_2"/>
    <exclude body1="torso_link_4" body2="arm_right_link_2"/>
    <exclude body1="arm_left_link_1" body2="arm_left_link_3"/>
    <exclude body1="arm_right_link_1" body2="arm_right_link_3"/>
    <exclude body1="arm_left_link_3" body2="arm_left_link_5"/>
    <exclude body1="arm_right_link_3" body2="arm_right_link_5"/>
    <exclude body1="arm_left_link_5" body2="arm_left_link_7"/>
    <exclude body1="gripper_left_finger_l" body2="gripper_left_finger_r"/>
    <exclude body1="gripper_right_finger_l" body2="gripper_right_finger_r"/>
    <exclude body1="arm_right_link_5" body2="arm_right_link_7"/>
  </contact>

  <tendon>
    <fixed name="gripper_left">
      <joint joint="gripper_left_l" coef="0.5"/>
      <joint joint="gripper_left_r" coef="0.5"/>
    </fixed>
    <fixed name="gripper_right">
      <joint joint="gripper_right_l" coef="0.5"/>
      <joint joint="gripper_right_r" coef="0.5"/>
    </fixed>
  </tendon>

  <equality>
    <joint joint1="gripper_left_l" joint2="gripper_left_r" solref="0.005 1"/>
    <joint joint1="gripper_right_l" joint2="gripper_right_r" solref="0.005 1"/>
  </equality>

  <actuator>
    <intvelocity name="base_x" class="base_xy" joint="base_x"/>
    <intvelocity name="base_y" class="base_xy" joint="base_y"/>
    <intvelocity name="base_yaw" class="base_yaw" joint="base_yaw"/>
    <intvelocity name="torso_1" class="torso" joint="torso_1" kv="2800" ctrlrange="-1.5 1.5"/>
    <intvelocity name="torso_2" class="torso" joint="torso_2" kv="1800" ctrlrange="-2 2"/>
    <intvelocity name="torso_3" class="torso" joint="torso_3" kv="900" ctrlrange="-2 2"/>
    <intvelocity name="torso_4" class="torso" joint="torso_4" kv="650" ctrlrange="-3 3"/>
    <intvelocity name="head_1" class="head" joint="head_1"/>
    <intvelocity name="head_2" class="head" joint="head_2"/>
    <intvelocity name="arm_left_1" class="shoulder" joint="arm_left_1"/>
    <intvelocity name="arm_left_2" class="shoulder" joint="arm_left_2"/>
    <intvelocity name="arm_left_3" class="shoulder_roll" joint="arm_left_3"/>
    <intvelocity name="arm_left_4" class="elbow" joint="arm_left_4"/>
    <intvelocity name="arm_left_5" class="forearm_roll" joint="arm_left_5"/>
    <intvelocity name="arm_left_6" class="wrist" joint="arm_left_6"/>
    <intvelocity name="arm_left_7" class="wrist" joint="arm_left_7"/>
    <intvelocity name="arm_right_1" class="shoulder" joint="arm_right_1"/>
    <intvelocity name="arm_right_2" class="shoulder" joint="arm_right_2"/>
    <intvelocity name="arm_right_3" class="shoulder_roll" joint="arm_right_3"/>
    <intvelocity name="arm_right_4" class="elbow" joint="arm_right_4"/>
    <intvelocity name="arm_right_5" class="forearm_roll" joint="arm_right_5"/>
    <intvelocity name="arm_right_6" class="wrist" joint="arm_right_6"/>
    <intvelocity name="arm_right_7" class="wrist" joint="arm_right_7"/>
    <general name="gripper_left" class="s1" tendon="gripper_left" dyntype="integrator" ctrlrange="-15 15"
             actlimited="true" actrange="0 1" forcerange="-140 140" gainprm="500.5" biastype="affine"
             biasprm="0 -10000 -100"/>
    <general name="gripper_right" class="s1" tendon="gripper_right" dyntype="integrator" ctrlrange="-15 15"
             actlimited="true" actrange="0 1" forcerange="-140 140" gainprm="500.5" biastype="affine"
             biasprm="0 -10000 -100"/>
  </actuator>

  <!-- The wrench the ground must exert on the robot (through the base's planar joints and the directions
       they hold rigid) for its actual motion, at base_ground in the base frame: `astribot_gym.tip_monitor`
       turns it into wheel loads at every physics step. -->
  <sensor>
    <force name="ground_force" site="base_ground"/>
    <torque name="ground_torque" site="base_ground"/>
  </sensor>

  <!-- qpos order: base_x base_y base_yaw | torso_1..4 | head_1 head_2 | arm_left_1..7 | left fingers l r |
       arm_right_1..7 | right fingers l r.  act order (the servo targets): the 25 actuators. ctrl is 0. -->
  <keyframe>
    <key name="home"
         qpos="0 0 0  0 0 0 0  0 0  0 0 0 0 0 0 0  0 0  0 0 0 0 0 0 0  0 0"
         act="0 0 0  0 0 0 0  0 0  0 0 0 0 0 0 0  0 0 0 0 0 0 0  0 0"/>
    <key name="ready"
         qpos="0 0 0  0 0 0 0  0 0.6  0 -0.03 -1.12 1.32 -0.37 0.41 0.32  0 0  0 -0.03 1.12 1.32 0.37 0.41 -0.32  0 0"
         act="0 0 0  0 0 0 0  0 0.6  0 -0.03 -1.12 1.32 -0.37 0.41 0.32  0 -0.03 1.12 1.32 0.37 0.41 -0.32  0 0"/>
    <key name="squat"
         qpos="0 0 0  1 -2 1 0  0 0.7  0 -0.03 -1.12 1.32 -0.37 0.41 0.32  0 0  0 -0.03 1.12 1.32 0.37 0.41 -0.32  0 0"
         act="0 0 0  1 -2 1 0  0 0.7  0 -0.03 -1.12 1.32 -0.37 0.41 0.32  0 -0.03 1.12 1.32 0.37 0.41 -0.32  0 0"/>
  </keyframe>
</mujoco>
