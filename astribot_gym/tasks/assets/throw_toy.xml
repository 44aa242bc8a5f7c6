<!-- ThrowToy: a small toy block on the floor in front of the S1 (the robot and the room come from
     astribot_s1/scene.xml). -->
<mujoco model="ThrowToy">
  <include file="astribot_s1/scene.xml"/>

  <worldbody>
    <body name="toy" pos="0.6 -0.15 0.02">
      <freejoint name="toy"/>
      <!-- a 10 x 4 x 4 cm plush block, 100 g -->
      <geom name="toy" type="box" size="0.05 0.02 0.02" mass="0.1" rgba="0.95 0.55 0.1 1" condim="4"
            friction="1.0 0.01 0.001"/>
    </body>
  </worldbody>
</mujoco>
