<!--
  The default layout (since 2026-12-14), in the spirit of the paper's (its figure is not
  available) and calibrated on its Table 1 (docs/REPRODUCTION.md): the lamp inside a
  360 x 435 mm room in the upper right whose one doorway (115 mm) opens to the west, and
  nothing else. The light is sensed through the walls (Khepera Simulator 2.0's light passes
  obstacles), so a robot that senses it must still find the way in. The layouts tried
  before it are in arena/candidates/; the default until 2026-12-14 is arena/corner.xml.
  Units: metres (1 mm = 0.001); the arena spans x, y in [0, 1] m, floor at z = 0.
  The contract every arena file meets is in arena/README.md.
-->
<mujoco model="paper">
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
    <geom name="room_south" type="box" pos="0.8 0.55 0.03" size="0.16 0.015 0.03" material="obstacle"/>
    <geom name="room_west_low" type="box" pos="0.625 0.62 0.03" size="0.015 0.085 0.03" material="obstacle"/>
    <geom name="room_west_high" type="box" pos="0.625 0.91 0.03" size="0.015 0.09 0.03" material="obstacle"/>
    <site name="lamp" type="sphere" pos="0.83 0.78 0.03" size="0.017" rgba="1 0.9 0.1 1"/>
    <light name="lamp" pos="0.83 0.78 0.08" dir="0 0 -1" diffuse="0.6 0.55 0.2" attenuation="1 0 20" castshadow="false"/>
  </worldbody>
</mujoco>
