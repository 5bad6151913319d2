<!--
  Candidate default layout (clutter), tried for issue 12's calibration on Table 1
  (docs/REPRODUCTION.md).
  The lamp in the open (over 250 mm from every wall) among seven posts and two bars:
  no wall leads to it and the straight lines to it are often blocked.
  Units: metres; the arena spans x, y in [0, 1] m. Contract: arena/README.md.
-->
<mujoco model="clutter">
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
    <geom name="obstacle_bar_a" type="box" pos="0.71 0.52 0.03" size="0.17 0.015 0.03" material="obstacle"/>
    <geom name="obstacle_bar_b" type="box" pos="0.42 0.78 0.03" size="0.015 0.12 0.03" material="obstacle"/>
    <geom name="post_1" type="cylinder" pos="0.2 0.25 0.03" size="0.045 0.03" material="obstacle"/>
    <geom name="post_2" type="cylinder" pos="0.45 0.22 0.03" size="0.045 0.03" material="obstacle"/>
    <geom name="post_3" type="cylinder" pos="0.78 0.25 0.03" size="0.045 0.03" material="obstacle"/>
    <geom name="post_4" type="cylinder" pos="0.22 0.55 0.03" size="0.045 0.03" material="obstacle"/>
    <geom name="post_5" type="cylinder" pos="0.85 0.8 0.03" size="0.045 0.03" material="obstacle"/>
    <geom name="post_6" type="cylinder" pos="0.2 0.85 0.03" size="0.045 0.03" material="obstacle"/>
    <geom name="post_7" type="cylinder" pos="0.62 0.88 0.03" size="0.045 0.03" material="obstacle"/>
    <site name="lamp" type="sphere" pos="0.64 0.68 0.03" size="0.017" rgba="1 0.9 0.1 1"/>
    <light name="lamp" pos="0.64 0.68 0.08" dir="0 0 -1" diffuse="0.6 0.55 0.2" attenuation="1 0 20" castshadow="false"/>
  </worldbody>
</mujoco>
