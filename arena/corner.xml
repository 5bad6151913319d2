<!--
  The default layout until 2026-12-14 (now arena/paper.xml), in the paper's spirit:
  the lamp stands in the upper-right part of the arena behind an L-shaped wall,
  so that from the lower and left parts the straight line to it is blocked and
  from most of the arena it is beyond the 250 mm range of the light sensors.
  Units: metres (1 mm = 0.001); the arena spans x, y in [0, 1] m, floor at z = 0.
  The contract every arena file meets is in arena/README.md.
-->
<mujoco model="corner">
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
    <!-- four walls, 20 mm thick, 60 mm high, inner faces at 0 and 1 m -->
    <geom name="wall_south" type="box" pos="0.5 -0.01 0.03" size="0.52 0.01 0.03" material="wall"/>
    <geom name="wall_north" type="box" pos="0.5 1.01 0.03" size="0.52 0.01 0.03" material="wall"/>
    <geom name="wall_west" type="box" pos="-0.01 0.5 0.03" size="0.01 0.52 0.03" material="wall"/>
    <geom name="wall_east" type="box" pos="1.01 0.5 0.03" size="0.01 0.52 0.03" material="wall"/>
    <!-- the L in front of the lamp: a long bar below it and a short one to its left -->
    <geom name="obstacle_bar" type="box" pos="0.72 0.62 0.03" size="0.2 0.015 0.03" material="obstacle"/>
    <geom name="obstacle_post" type="box" pos="0.535 0.74 0.03" size="0.015 0.135 0.03" material="obstacle"/>
    <!-- two more obstacles in the open part of the arena -->
    <geom name="obstacle_block" type="box" pos="0.28 0.32 0.03" size="0.07 0.05 0.03" euler="0 0 30" material="obstacle"/>
    <geom name="obstacle_pillar" type="cylinder" pos="0.70 0.25 0.03" size="0.06 0.03" material="obstacle"/>
    <!-- the goal light: a site (not a geom, so rays and contacts never see it) -->
    <site name="lamp" type="sphere" pos="0.85 0.85 0.03" size="0.017" rgba="1 0.9 0.1 1"/>
    <light name="lamp" pos="0.85 0.85 0.08" dir="0 0 -1" diffuse="0.6 0.55 0.2" attenuation="1 0 20" castshadow="false"/>
  </worldbody>
</mujoco>
