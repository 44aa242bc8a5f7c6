<!-- DeliverDrink: a can of drink on a side table beside the S1, a wall ahead with a latched door, and a desk
     in the room beyond (the robot and the floor come from astribot_s1/scene.xml).

     The wall's frame (`wall`) is at the middle of the doorway on the wall's near face, at floor level: the
     wall is 10 cm thick along +x, 2.3 m tall, the doorway 1 m wide (y in [-0.5, 0.5]) and 2.05 m tall. The door
     (`door`, a hinge on the doorway's right edge at the wall's far face, + opening into the far room, 0 shut
     against its stop) is a 96 cm x 2 m leaf, 4 cm thick, with a lever handle 86 cm from the hinge at 1 m.

     The latch is the handle itself: the handle (`handle`, a hinge about the door's normal, + pressing
     the lever down, sprung up against its 0 stop) carries the lever on the near side and, inside the
     leaf, a tongue that runs out past the leaf's free edge into the gap at the jamb, in front of a keeper
     on the jamb. Pushed, the door stops on the keeper; with the lever pressed down by 0.5 rad or more
     the tongue has swung up over the keeper and the door swings freely. The door does not re-latch.

     Contacts: the leaf ignores its own handle (the tongue runs inside it) and the wall (it hangs in the
     doorway on its hinge); the tongue touches the keeper. -->
<mujoco model="DeliverDrink">
  <include file="astribot_s1/scene.xml"/>

  <default>
    <default class="wall">
      <geom type="box" material="wall" condim="3" friction="0.6 0.005 0.0001"/>
    </default>
    <default class="furniture">
      <geom type="box" material="wood" condim="3" friction="0.8 0.005 0.0001"/>
    </default>
  </default>

  <asset>
    <material name="wall" rgba="0.85 0.83 0.78 1"/>
    <material name="door" rgba="0.55 0.38 0.24 1" specular="0.2"/>
    <material name="metal" rgba="0.75 0.76 0.78 1" specular="0.6" shininess="0.7"/>
    <material name="wood" rgba="0.62 0.45 0.3 1"/>
    <material name="desk" rgba="0.35 0.36 0.4 1"/>
    <material name="can" rgba="0.75 0.1 0.12 1" specular="0.5" shininess="0.6"/>
    <material name="can_top" rgba="0.8 0.8 0.82 1" specular="0.6" shininess="0.7"/>
  </asset>

  <worldbody>
    <body name="wall" pos="2.0 0 0">
      <geom class="wall" name="wall_left" size="0.05 1.5 1.15" pos="0.05 2.0 1.15"/>
      <geom class="wall" name="wall_right" size="0.05 1.5 1.15" pos="0.05 -2.0 1.15"/>
      <geom class="wall" name="wall_lintel" size="0.05 0.5 0.125" pos="0.05 0 2.175"/>
      <!-- on the left jamb, in front of the tongue's tip when the door is shut: the keeper -->
      <geom class="wall" name="keeper" size="0.012 0.018 0.03" pos="0.072 0.482 1.015" material="metal"/>
      <!-- the far room, for the base's region predicate: beyond the wall, within reach of the desk -->
      <!-- high above the near room, looking over the wall: both rooms (the robot's `follow` view is blocked by the wall) -->
      <camera name="overview" pos="-1.4 2.4 5.2" xyaxes="-0.7809 -0.6247 0 0.5163 -0.6454 0.5630" fovy="50"/>
      <site name="far_room" type="box" size="1.0 1.0 0.5" pos="1.1 0 0.5" rgba="0 0 1 0.05" group="5"/>

      <body name="door" pos="0.07 -0.5 0">
        <joint name="door" type="hinge" axis="0 0 -1" range="0 1.75" damping="3" frictionloss="0.5"/>
        <geom name="door" type="box" size="0.02 0.48 1.0" pos="-0.02 0.48 1.005" mass="12" material="door"
              condim="3" friction="0.6 0.005 0.0001"/>
        <body name="handle" pos="-0.02 0.86 1.0">
          <joint name="handle" type="hinge" axis="1 0 0" range="0 0.9" stiffness="1.0" springref="-0.3"
                 damping="0.05"/>
          <geom name="handle_rose" type="cylinder" size="0.025 0.006" pos="-0.026 0 0" zaxis="1 0 0"
                material="metal" mass="0.05"/>
          <geom name="handle_neck" type="capsule" size="0.009" fromto="-0.026 0 0 -0.07 0 0" material="metal"
                mass="0.05"/>
          <geom name="handle_lever" type="capsule" size="0.01" fromto="-0.07 0 0 -0.07 -0.13 0" material="metal"
                mass="0.1" condim="4" friction="0.9 0.01 0.001"/>
          <!-- inside the leaf and out past its free edge (at 0.1) into the gap at the jamb -->
          <geom name="handle_tongue" type="box" size="0.008 0.065 0.005" pos="0 0.065 0" material="metal"
                mass="0.03" friction="0.2 0.005 0.0001"/>
        </body>
      </body>
    </body>

    <!-- a 40 x 40 cm side table, 70 cm tall, to the robot's front right -->
    <body name="table" pos="0.5 -0.5 0">
      <geom class="furniture" name="table_top" size="0.2 0.2 0.015" pos="0 0 0.685"/>
      <geom class="furniture" name="table_leg" size="0.04 0.04 0.335" pos="0 0 0.335"/>
      <geom class="furniture" name="table_foot" size="0.18 0.18 0.01" pos="0 0 0.01"/>
    </body>

    <!-- in the far room: a 90 x 50 cm desk, 75 cm tall -->
    <body name="desk" pos="3.45 0.25 0">
      <geom class="furniture" name="desk_top" size="0.25 0.45 0.015" pos="0 0 0.735" material="desk"/>
      <geom class="furniture" name="desk_leg_l" size="0.23 0.02 0.36" pos="0 0.42 0.36" material="desk"/>
      <geom class="furniture" name="desk_leg_r" size="0.23 0.02 0.36" pos="0 -0.42 0.36" material="desk"/>
      <!-- on the desk top, for a standing can's centre: inside the top's outline, up to 15 cm above it -->
      <site name="desk_top" type="box" size="0.22 0.42 0.075" pos="0 0 0.825" rgba="0 1 0 0.1" group="5"/>
    </body>

    <!-- a 330 ml can: 6.4 cm across, 12 cm tall, 350 g -->
    <body name="drink" pos="0.5 -0.45 0.76">
      <freejoint name="drink"/>
      <geom name="drink" type="cylinder" size="0.032 0.06" mass="0.35" material="can" condim="4"
            friction="1.0 0.01 0.001"/>
      <geom name="drink_top" type="cylinder" size="0.028 0.002" pos="0 0 0.06" material="can_top"
            contype="0" conaffinity="0" mass="0.001"/>
    </body>
  </worldbody>

  <contact>
    <exclude body1="door" body2="handle"/>
    <exclude body1="wall" body2="door"/>
  </contact>
</mujoco>
