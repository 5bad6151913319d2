<!--
  The harder layout: the lamp sits in the far corner of a three-corridor maze, so a
  robot from most start points must turn twice before it can sense the light.
  Units: metres; x, y in [0, 1] m; floor at z = 0. Contract: arena/README.md.
-->
<mujoco model="maze">
  <asset>
    <texture name="grid" type="2d" builtin="checker" width="512" height="512"
             rgb1="0.82 0.82 0.80" rgb2="0.76 0.76 0.74"/>
    <material name="floor" texture="grid" texrepeat="10 10"/>
    <material name="wall" rgba="0.45 0.32 0.22 1"/>
    <material name="obstacle" rgba="0.55 0.40 0.28 1"/>
  </asset>
  <worldbody>
    <light name="top" pos="0.5 0.5 2.0" dir="0 0 -1" directional="true" castshadow="false"/>
    <geom name="floor" type="plane" pos="0.5 0.5 0" size="0.5 0.5 0.01" material="floor"
          friction="1.0 0.005 0.0001"/>
    <geom name="wall_south" type="box" pos="0.5 -0.01 0.03" size="0.52 0.01 0.03" material="wall"/>
    <geom name="wall_north" type="box" pos="0.5 1.01 0.03" size="0.52 0.01 0.03" material="wall"/>
    <geom name="wall_west" type="box" pos="-0.01 0.5 0.03" size="0.01 0.52 0.03" material="wall"/>
    <geom name="wall_east" type="box" pos="1.01 0.5 0.03" size="0.01 0.52 0.03" material="wall"/>
    <!-- two long baffles leave a gap at alternate ends -->
    <geom name="obstacle_baffle_low" type="box" pos="0.39 0.33 0.03" size="0.39 0.015 0.03" material="obstacle"/>
    <geom name="obstacle_baffle_high" type="box" pos="0.61 0.66 0.03" size="0.39 0.015 0.03" material="obstacle"/>
    <geom name="obstacle_post_1" type="cylinder" pos="0.25 0.15 0.03" size="0.04 0.03" material="obstacle"/>
    <geom name="obstacle_post_2" type="cylinder" pos="0.70 0.50 0.03" size="0.04 0.03" material="obstacle"/>
    <geom name="obstacle_post_3" type="box" pos="0.45 0.85 0.03" size="0.03 0.06 0.03" material="obstacle"/>
    <site name="lamp" type="sphere" pos="0.12 0.88 0.03" size="0.017" rgba="1 0.9 0.1 1"/>
    <light name="lamp" pos="0.12 0.88 0.08" dir="0 0 -1" diffuse="0.6 0.55 0.2" attenuation="1 0 20" castshadow="false"/>
  </worldbody>
</mujoco>
