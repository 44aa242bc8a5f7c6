<!-- OrganizeShoes: a pair of shoes on a carpet and a two-shelf shoe rack (the robot and the room come from
     astribot_s1/scene.xml). The rack's frame is at the middle of its front edge at floor level, its
     depth along +x; shelf boards at 10 and 34 cm. Each shoe's frame is at the centre of its sole, its x
     axis from heel to toe; the upper is open at the back (a collar), so a gripper can pinch the heel
     counter, one jaw inside the shoe and one outside. -->
<mujoco model="OrganizeShoes">
  <include file="astribot_s1/scene.xml"/>

  <default>
    <default class="furniture">
      <geom type="box" material="rack" condim="3" friction="0.8 0.005 0.0001"/>
    </default>
    <default class="shoe">
      <geom type="box" material="shoe" condim="4" friction="1.0 0.01 0.001"/>
    </default>
  </default>

  <asset>
    <material name="rack" rgba="0.35 0.36 0.4 1"/>
    <material name="shelf" rgba="0.62 0.45 0.3 1"/>
    <material name="carpet" rgba="0.55 0.2 0.22 1"/>
    <material name="shoe" rgba="0.15 0.3 0.55 1"/>
    <material name="sole" rgba="0.92 0.92 0.9 1"/>
  </asset>

  <worldbody>
    <!-- a 0.9 x 0.9 m carpet: seen, not felt (a shoe on it touches the floor) -->
    <geom name="carpet" type="box" size="0.45 0.45 0.001" pos="1.05 -0.05 0.001" material="carpet"
          contype="0" conaffinity="0"/>

    <body name="rack" pos="1.4 1.0 0">
      <geom class="furniture" name="rack_side_left" size="0.16 0.012 0.2" pos="0.16 0.362 0.2"/>
      <geom class="furniture" name="rack_side_right" size="0.16 0.012 0.2" pos="0.16 -0.362 0.2"/>
      <geom class="furniture" name="shelf_low" size="0.16 0.35 0.012" pos="0.16 0 0.088" material="shelf"/>
      <geom class="furniture" name="shelf_high" size="0.16 0.35 0.012" pos="0.16 0 0.328" material="shelf"/>
      <!-- where a shoe standing on each shelf is (its every corner; 14 cm of headroom) -->
      <site name="shelf_low_space" type="box" size="0.16 0.35 0.07" pos="0.16 0 0.168" rgba="0 1 0 0.1" group="5"/>
      <site name="shelf_high_space" type="box" size="0.16 0.35 0.07" pos="0.16 0 0.408" rgba="0 1 0 0.1" group="5"/>
    </body>

    <!-- each shoe: 28 x 10 x 10.4 cm, 0.4 kg; sole, closed toe box, side walls and an 8 mm heel counter -->
    <body name="shoe_left" pos="1.0 0.12 0.012">
      <freejoint name="shoe_left"/>
      <geom class="shoe" name="shoe_left_sole" size="0.14 0.05 0.012" mass="0.2" material="sole"/>
      <geom class="shoe" name="shoe_left_toe" size="0.06 0.05 0.03" pos="0.08 0 0.042" mass="0.1"/>
      <geom class="shoe" name="shoe_left_side_l" size="0.075 0.004 0.035" pos="-0.055 0.046 0.047" mass="0.03"/>
      <geom class="shoe" name="shoe_left_side_r" size="0.075 0.004 0.035" pos="-0.055 -0.046 0.047" mass="0.03"/>
      <geom class="shoe" name="shoe_left_heel" size="0.004 0.05 0.04" pos="-0.134 0 0.052" mass="0.04"/>
    </body>
    <body name="shoe_right" pos="1.0 -0.12 0.012">
      <freejoint name="shoe_right"/>
      <geom class="shoe" name="shoe_right_sole" size="0.14 0.05 0.012" mass="0.2" material="sole"/>
      <geom class="shoe" name="shoe_right_toe" size="0.06 0.05 0.03" pos="0.08 0 0.042" mass="0.1"/>
      <geom class="shoe" name="shoe_right_side_l" size="0.075 0.004 0.035" pos="-0.055 0.046 0.047" mass="0.03"/>
      <geom class="shoe" name="shoe_right_side_r" size="0.075 0.004 0.035" pos="-0.055 -0.046 0.047" mass="0.03"/>
      <geom class="shoe" name="shoe_right_heel" size="0.004 0.05 0.04" pos="-0.134 0 0.052" mass="0.04"/>
    </body>
  </worldbody>
</mujoco>
