<!-- StoreCatFood: a 2 kg bag of cat food on the floor and a low cabinet with a hinged door (the robot
     and the room come from astribot_s1/scene.xml). The cabinet's frame is at the middle of its front
     face at floor level; its interior floor is 27 cm up, and its door hinges on the cabinet's left (+y)
     edge and opens toward the robot. -->
<mujoco model="StoreCatFood">
  <include file="astribot_s1/scene.xml"/>

  <default>
    <default class="furniture">
      <geom type="box" material="wood" condim="3" friction="0.7 0.005 0.0001"/>
    </default>
  </default>

  <asset>
    <material name="wood" rgba="0.62 0.45 0.3 1"/>
    <material name="door" rgba="0.7 0.55 0.38 1"/>
    <material name="bag" rgba="0.2 0.45 0.75 1"/>
    <material name="seam" rgba="0.85 0.85 0.9 1"/>
  </asset>

  <worldbody>
    <body name="cabinet" pos="1.25 0 0">
      <!-- on a 22 cm plinth: the door swings above the robot's base -->
      <geom class="furniture" name="cabinet_plinth" size="0.19 0.25 0.11" pos="0.21 0 0.11"/>
      <geom class="furniture" name="cabinet_bottom" size="0.2 0.27 0.025" pos="0.2 0 0.245"/>
      <geom class="furniture" name="cabinet_top" size="0.2 0.27 0.02" pos="0.2 0 0.65"/>
      <geom class="furniture" name="cabinet_left" size="0.2 0.025 0.18" pos="0.2 0.245 0.45"/>
      <geom class="furniture" name="cabinet_right" size="0.2 0.025 0.18" pos="0.2 -0.245 0.45"/>
      <geom class="furniture" name="cabinet_back" size="0.02 0.27 0.21" pos="0.42 0 0.46"/>
      <site name="cabinet_interior" type="box" size="0.2 0.22 0.185" pos="0.2 0 0.445" rgba="0 1 0 0.1" group="5"/>
      <body name="door" pos="0 0.27 0">
        <joint name="door" type="hinge" axis="0 0 -1" range="0 1.9" damping="1.0" frictionloss="0.3"/>
        <geom name="door" class="furniture" size="0.01 0.27 0.21" pos="-0.01 -0.27 0.45" material="door" mass="1.2"/>
      </body>
    </body>

    <body name="cat_food" pos="0.57 0 0.07">
      <freejoint name="cat_food"/>
      <!-- a 12 x 22 x 14 cm, 2 kg pouch with two heat-sealed top seams (8 mm thick, 5 cm tall) that the
           grippers pinch -->
      <geom name="cat_food" type="box" size="0.06 0.11 0.07" mass="1.9" material="bag" condim="4"
            friction="0.8 0.01 0.001"/>
      <geom name="seam_left" type="box" size="0.05 0.004 0.025" pos="0 0.095 0.095" mass="0.05" material="seam"
            condim="4" friction="1.0 0.01 0.001"/>
      <geom name="seam_right" type="box" size="0.05 0.004 0.025" pos="0 -0.095 0.095" mass="0.05" material="seam"
            condim="4" friction="1.0 0.01 0.001"/>
    </body>
  </worldbody>

  <contact>
    <exclude body1="cabinet" body2="door"/>
  </contact>
</mujoco>
