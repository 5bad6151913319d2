<!--
  Candidate default layout (room-wide), tried for issue 12's calibration on Table 1
  (docs/REPRODUCTION.md).
  The lamp inside a 360 x 435 mm room in the upper right whose one doorway (155 mm) opens
  to the west: the light is sensed through the walls (KS light passes obstacles), the way in
  must be found. Two obstacles in the open.
  Units: metres; the arena spans x, y in [0, 1] m. Contract: arena/README.md.
-->
<mujoco model="room-wide">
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
    <geom name="room_west_low" type="box" pos="0.625 0.60 0.03" size="0.015 0.065 0.03" material="obstacle"/>
    <geom name="room_west_high" type="box" pos="0.625 0.91 0.03" size="0.015 0.09 0.03" material="obstacle"/>
    <geom name="obstacle_block" type="box" pos="0.28 0.32 0.03" size="0.07 0.05 0.03" euler="0 0 30" material="obstacle"/>
    <geom name="obstacle_pillar" type="cylinder" pos="0.3 0.75 0.03" size="0.06 0.03" material="obstacle"/>
    <site name="lamp" type="sphere" pos="0.83 0.78 0.03" size="0.017" rgba="1 0.9 0.1 1"/>
    <light name="lamp" pos="0.83 0.78 0.08" dir="0 0 -1" diffuse="0.6 0.55 0.2" attenuation="1 0 20" castshadow="false"/>
  </worldbody>
</mujoco>
