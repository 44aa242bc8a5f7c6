<!-- ThrowTrash: a used paper cup on a stool beside the S1 and a push-button trash bin ahead of it (the robot
     and the room come from astribot_s1/scene.xml).

     The bin's frame is at the middle of its front face at floor level, its depth along +x (32 x 36 cm,
     55 cm tall, 1 cm walls on a 3 cm base). Its lid hinges on the back edge of the top (`lid`, +: opening) on a spring
     that opens it to its 1.1 rad stop unless the latch holds it. The latch is the push button (`button`,
     a slide along +x, sprung back out): the button's stem runs in through the front wall below the rim,
     up, and back out as a tooth that hangs over the lip of a tab under the lid's front edge. Pressed in
     by 13 mm or more, the tooth clears the lip and the lid swings up. A ramp on the tooth's top pushes
     the button in as a closing lid's lip comes down on it, and the button springs back over the lip: the
     lid clicks shut. The button is as pale as the gripper, as on the paper's bin.

     Contacts: the lid rests on its hinge range (0 = shut), so the bin's walls ignore the lid and the
     button (the stem passes through the wall); the tooth and the lip touch. -->
<mujoco model="ThrowTrash">
  <include file="astribot_s1/scene.xml"/>

  <default>
    <default class="bin">
      <geom type="box" material="bin" condim="3" friction="0.7 0.005 0.0001"/>
    </default>
    <default class="latch">
      <geom type="box" material="button" condim="3" friction="0.1 0.005 0.0001" solref="0.004 1"/>
    </default>
  </default>

  <asset>
    <material name="bin" rgba="0.62 0.64 0.66 1" specular="0.4" shininess="0.5"/>
    <material name="lid" rgba="0.55 0.57 0.6 1" specular="0.4" shininess="0.5"/>
    <material name="button" rgba="0.9 0.9 0.88 1" specular="0.3" shininess="0.4"/>
    <material name="stool" rgba="0.62 0.45 0.3 1"/>
    <material name="cup" rgba="0.93 0.9 0.82 1"/>
    <material name="cup_band" rgba="0.7 0.2 0.15 1"/>
  </asset>

  <worldbody>
    <body name="bin" pos="1.5 0 0">
      <geom class="bin" name="bin_floor" size="0.15 0.17 0.015" pos="0.16 0 0.015"/>
      <geom class="bin" name="bin_front" size="0.005 0.18 0.275" pos="0.005 0 0.275"/>
      <geom class="bin" name="bin_back" size="0.005 0.18 0.275" pos="0.315 0 0.275"/>
      <geom class="bin" name="bin_left" size="0.15 0.005 0.275" pos="0.16 0.175 0.275"/>
      <geom class="bin" name="bin_right" size="0.15 0.005 0.275" pos="0.16 -0.175 0.275"/>
      <!-- inside the bin, from 5 mm below the top of its floor (a resting cup sinks in a little) to the rim -->
      <site name="bin_interior" type="box" size="0.15 0.17 0.2625" pos="0.16 0 0.2875" rgba="0 1 0 0.1" group="5"/>

      <body name="lid" pos="0.32 0 0.55">
        <joint name="lid" type="hinge" axis="0 1 0" range="0 1.1" stiffness="0.7" springref="1.9" damping="0.2"
               frictionloss="0.02"/>
        <geom name="lid" type="box" size="0.166 0.186 0.006" pos="-0.166 0 0.006" mass="0.4" material="lid"
              condim="3" friction="0.7 0.005 0.0001"/>
        <!-- under the front edge, 4 mm behind the front wall: a tab with a lip pointing into the bin -->
        <geom class="latch" name="lid_tab" size="0.002 0.015 0.02" pos="-0.306 -0.08 -0.02" mass="0.005" material="lid"/>
        <geom class="latch" name="lid_lip" size="0.009 0.015 0.004" pos="-0.299 -0.08 -0.036" mass="0.005" material="lid"/>
      </body>

      <body name="button" pos="0 -0.08 0">
        <joint name="button" type="slide" axis="1 0 0" range="0 0.016" stiffness="150" springref="-0.01"
               damping="2"/>
        <!-- the cap, 12 mm proud of the front face, 3 x 2 cm -->
        <geom class="latch" name="button" size="0.006 0.015 0.01" pos="-0.006 0 0.503" mass="0.01"/>
        <geom class="latch" name="button_stem" size="0.0225 0.005 0.003" pos="0.0225 0 0.503" mass="0.005"/>
        <geom class="latch" name="button_riser" size="0.0025 0.005 0.0105" pos="0.0425 0 0.513" mass="0.002"/>
        <!-- the tooth: a flat underside over the lip, and a 45 degree ramp on top -->
        <geom class="latch" name="button_tooth" size="0.0125 0.006 0.002" pos="0.0325 0 0.5215" mass="0.002"/>
        <geom class="latch" name="button_ramp" size="0.0085 0.006 0.0085" pos="0.032 0 0.531" quat="0.9238795 0 0.3826834 0"
              mass="0.002"/>
      </body>
    </body>

    <!-- a 30 x 30 cm stool, 45 cm tall, to the robot's front left -->
    <body name="stool" pos="0.5 0.55 0">
      <geom name="stool_top" type="box" size="0.15 0.15 0.015" pos="0 0 0.435" material="stool" condim="3"
            friction="0.8 0.005 0.0001"/>
      <geom name="stool_leg" type="box" size="0.12 0.12 0.21" pos="0 0 0.21" material="stool" condim="3"/>
    </body>

    <!-- a used paper cup, 20 g: 6 cm across, 9 cm tall -->
    <body name="cup" pos="0.5 0.44 0.495">
      <freejoint name="cup"/>
      <geom name="cup" type="cylinder" size="0.03 0.045" mass="0.018" material="cup" condim="4"
            friction="1.0 0.01 0.001"/>
      <geom name="cup_band" type="cylinder" size="0.0305 0.012" pos="0 0 0.015" mass="0.002" material="cup_band"
            contype="0" conaffinity="0"/>
    </body>
  </worldbody>

  <contact>
    <exclude body1="bin" body2="lid"/>
    <exclude body1="bin" body2="button"/>
  </contact>
</mujoco>
