<!--
  The S1 in an empty room: floor, lights, sky. Task scenes include s1.xml the same way.
  Rendering budget: no shadows (castshadow false) and no offscreen multisampling; on a 2-core llvmpipe machine
  shadow maps dominate render cost (see README.md). The floor uses contype 2 / conaffinity 1 so that the
  slide-driven base never touches it while arms, objects and furniture do.
-->
<mujoco model="astribot_s1 scene">
  <include file="s1.xml"/>

  <statistic center="0.3 0 0.9" extent="2.2" meansize="0.05"/>

  <visual>
    <headlight diffuse="0.55 0.55 0.55" ambient="0.35 0.35 0.35" specular="0 0 0"/>
    <rgba haze="0.15 0.25 0.35 1"/>
    <quality shadowsize="0" offsamples="0"/>
    <map znear="0.005" zfar="50"/>
    <global azimuth="150" elevation="-20" offwidth="1280" offheight="720"/>
  </visual>

  <asset>
    <texture type="skybox" builtin="gradient" rgb1="0.55 0.7 0.85" rgb2="0.1 0.15 0.2" width="32" height="256"/>
    <texture type="2d" name="floor" builtin="checker" mark="edge" rgb1="0.45 0.42 0.38" rgb2="0.5 0.47 0.43"
             markrgb="0.6 0.6 0.6" width="300" height="300"/>
    <material name="floor" texture="floor" texuniform="true" texrepeat="4 4" reflectance="0"/>
  </asset>

  <worldbody>
    <light name="sun" pos="0 0 5" dir="0.3 0.2 -1" directional="true" castshadow="false"
           diffuse="0.6 0.6 0.6" specular="0.1 0.1 0.1"/>
    <geom name="floor" type="plane" size="0 0 0.05" material="floor" contype="2" conaffinity="1"
          condim="3" friction="0.8 0.005 0.0001"/>
  </worldbody>
</mujoco>
