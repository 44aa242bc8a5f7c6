<!-- PickUpToys: three toys on the floor in front of the S1 and an open storage bin beyond them (the robot
     and the room come from astribot_s1/scene.xml). The bin's frame is at the centre of its floor, at
     floor level. -->
<mujoco model="PickUpToys">
  <include file="astribot_s1/scene.xml"/>

  <default>
    <default class="bin">
      <geom type="box" material="bin" condim="3" friction="0.8 0.005 0.0001"/>
    </default>
    <default class="toy">
      <geom condim="4" friction="1.0 0.01 0.001"/>
    </default>
  </default>

  <asset>
    <material name="bin" rgba="0.3 0.62 0.45 1"/>
    <material name="plush" rgba="0.72 0.5 0.3 1"/>
    <material name="plush_dark" rgba="0.45 0.28 0.15 1"/>
    <material name="drum" rgba="0.85 0.2 0.2 1"/>
    <material name="drum_skin" rgba="0.95 0.9 0.75 1"/>
    <material name="bone" rgba="0.95 0.8 0.2 1"/>
  </asset>

  <worldbody>
    <!-- a 30 x 46 cm, 18 cm tall open bin (inner 28 x 44 x 16 cm, a 2 cm floor) -->
    <body name="bin" pos="0.87 0 0">
      <geom class="bin" name="bin_floor" size="0.15 0.23 0.01" pos="0 0 0.01"/>
      <geom class="bin" name="bin_near" size="0.005 0.23 0.09" pos="-0.145 0 0.09"/>
      <geom class="bin" name="bin_far" size="0.005 0.23 0.09" pos="0.145 0 0.09"/>
      <geom class="bin" name="bin_left" size="0.14 0.005 0.09" pos="0 0.225 0.09"/>
      <geom class="bin" name="bin_right" size="0.14 0.005 0.09" pos="0 -0.225 0.09"/>
      <!-- inside the bin (from 5 mm below its floor's top: resting toys sink in a little), and the space a toy let go of over it may be in (up to 25 cm above the rim) -->
      <site name="bin_interior" type="box" size="0.14 0.22 0.085" pos="0 0 0.1" rgba="0 1 0 0.1" group="5"/>
      <site name="bin_opening" type="box" size="0.14 0.22 0.21" pos="0 0 0.22" rgba="0 0 1 0.1" group="5"/>
    </body>

    <!-- a plush teddy, 0.15 kg: body, head, ears and limbs (soft-looking, irregular); lies on its back -->
    <body name="teddy" pos="0.53 -0.28 0.03">
      <freejoint name="teddy"/>
      <geom class="toy" name="teddy_body" type="capsule" size="0.03 0.025" zaxis="1 0 0" mass="0.08" material="plush"/>
      <geom class="toy" name="teddy_head" type="sphere" size="0.03" pos="0.075 0 0" mass="0.03" material="plush"/>
      <geom class="toy" name="teddy_ear_l" type="sphere" size="0.011" pos="0.095 0.022 0.012" mass="0.002" material="plush_dark"/>
      <geom class="toy" name="teddy_ear_r" type="sphere" size="0.011" pos="0.095 -0.022 0.012" mass="0.002" material="plush_dark"/>
      <geom class="toy" name="teddy_arm_l" type="capsule" size="0.011 0.018" pos="0.02 0.04 -0.01" zaxis="0 1 0" mass="0.01" material="plush"/>
      <geom class="toy" name="teddy_arm_r" type="capsule" size="0.011 0.018" pos="0.02 -0.04 -0.01" zaxis="0 1 0" mass="0.01" material="plush"/>
      <geom class="toy" name="teddy_leg_l" type="capsule" size="0.013 0.02" pos="-0.06 0.022 -0.012" zaxis="1 0 0" mass="0.01" material="plush_dark"/>
      <geom class="toy" name="teddy_leg_r" type="capsule" size="0.013 0.02" pos="-0.06 -0.022 -0.012" zaxis="1 0 0" mass="0.01" material="plush_dark"/>
    </body>

    <!-- a toy drum, 0.12 kg: 6.4 cm across, 7 cm tall, standing -->
    <body name="drum" pos="0.53 0.28 0.035">
      <freejoint name="drum"/>
      <geom class="toy" name="drum" type="cylinder" size="0.032 0.03" mass="0.1" material="drum"/>
      <geom class="toy" name="drum_skin" type="cylinder" size="0.033 0.005" pos="0 0 0.03" mass="0.02" material="drum_skin"/>
    </body>

    <!-- a toy bone, 0.1 kg: a 20 cm bar, 3.6 cm thick, with round knobs at both ends; lies flat -->
    <body name="bone" pos="0.5 0 0.018">
      <freejoint name="bone"/>
      <geom class="toy" name="bone_bar" type="box" size="0.018 0.075 0.018" mass="0.07" material="bone"/>
      <geom class="toy" name="bone_knob_l" type="sphere" size="0.026" pos="0 0.09 0.008" mass="0.015" material="bone"/>
      <geom class="toy" name="bone_knob_r" type="sphere" size="0.026" pos="0 -0.09 0.008" mass="0.015" material="bone"/>
    </body>
  </worldbody>
</mujoco>
