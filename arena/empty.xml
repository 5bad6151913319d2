<!--
  The empty arena: four walls and the lamp. Units: metres; x, y in [0, 1] m; floor at z = 0.
  The contract every arena file meets is in arena/README.md.
-->
<mujoco model="empty">
  <asset>
    <texture name="grid" type="2d" builtin="checker" width="512" height="512"
             rgb1="0.82 0.82 0.80" rgb2="0.76 0.76 0.74"/>
    <material name="floor" texture="grid" texrepeat="10 10"/>
    <material name="wall" rgba="0.45 0.32 0.22 1"/>
  </asset>
  <worldbody>
    <light name="top" pos="0.5 0.5 2.0" dir="0 0 -1" directional="true" castshadow="false"/>
    <geom name="floor" type="plane" pos="0.5 0.5 0" size="0.5 0.5 0.01" material="floor"
          friction="1.0 0.005 0.0001"/>
    <geom name="wall_south" type="box" pos="0.5 -0.01 0.03" size="0.52 0.01 0.03" material="wall"/>
    <geom name="wall_north" type="box" pos="0.5 1.01 0.03" size="0.52 0.01 0.03" material="wall"/>
    <geom name="wall_west" type="box" pos="-0.01 0.5 0.03" size="0.01 0.52 0.03" material="wall"/>
    <geom name="wall_east" type="box" pos="1.01 0.5 0.03" size="0.01 0.52 0.03" material="wall"/>
    <site name="lamp" type="sphere" pos="0.8 0.8 0.03" size="0.017" rgba="1 0.9 0.1 1"/>
    <light name="lamp" pos="0.8 0.8 0.08" dir="0 0 -1" diffuse="0.6 0.55 0.2" attenuation="1 0 20" castshadow="false"/>
  </worldbody>
</mujoco>
