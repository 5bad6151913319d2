<!--
  Imported from the Khepera Simulator 2.0 world T.world by scripts/import_world.py
  (docs/KS-WORLDS.md). Bricks 52.5 x 22.5 mm, corks 18.5 mm across: sizes calibrated
  against the file's own occupancy bitmap (IoU 0.917). Geom numbers are the
  file's object order (0-based). The goal ('lamp') is lamp 0 of the file's 3 (0-based, in file order);
  every lamp shines.
  Units: metres (1 mm = 0.001); y upwards (the file's y is downwards); floor at z = 0.
  The contract every arena file meets is in arena/README.md.

  The layout is distributed with Khepera Simulator 2.0:
  Khepera Simulator, Copyright (c) 1995 Olivier MICHEL,
  MAGE team, i3S laboratory, CNRS, University of Nice - Sophia Antipolis, FRANCE.
  Permission is hereby granted to copy this package for free distribution.
  The author's name and this copyright notice must be included in any copy.
  Commercial use is forbidden.
-->
<mujoco model="ks-T">
  <asset>
    <texture name="grid" type="2d" builtin="checker" width="512" height="512"
             rgb1="0.82 0.82 0.80" rgb2="0.76 0.76 0.74"/>
    <material name="floor" texture="grid" texrepeat="10 10"/>
    <material name="wall" rgba="0.45 0.32 0.22 1"/>
    <material name="obstacle" rgba="0.55 0.40 0.28 1"/>
    <material name="cork" rgba="0.72 0.58 0.38 1"/>
  </asset>
  <worldbody>
    <light name="top" pos="0.5 0.5 2.0" dir="0 0 -1" directional="true" castshadow="false"/>
    <geom name="floor" type="plane" pos="0.5 0.5 0" size="0.5 0.5 0.01" material="floor"
          friction="1.0 0.005 0.0001"/>
    <!-- bricks facing the outside close the arena: its walls -->
    <geom name="wall_003" type="box" pos="0.5 0.03 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="wall"/>
    <geom name="wall_004" type="box" pos="0.55 0.03 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="wall"/>
    <geom name="wall_005" type="box" pos="0.586 0.044 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="wall"/>
    <geom name="wall_006" type="box" pos="0.464 0.044 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="wall"/>
    <geom name="wall_007" type="box" pos="0.586 0.094 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="wall"/>
    <geom name="wall_008" type="box" pos="0.464 0.094 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="wall"/>
    <geom name="wall_009" type="box" pos="0.464 0.144 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="wall"/>
    <geom name="wall_010" type="box" pos="0.586 0.144 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="wall"/>
    <geom name="wall_011" type="box" pos="0.464 0.194 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="wall"/>
    <geom name="wall_012" type="box" pos="0.586 0.194 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="wall"/>
    <geom name="wall_013" type="box" pos="0.586 0.244 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="wall"/>
    <geom name="wall_014" type="box" pos="0.464 0.244 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="wall"/>
    <geom name="wall_015" type="box" pos="0.464 0.294 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="wall"/>
    <geom name="wall_016" type="box" pos="0.586 0.294 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="wall"/>
    <geom name="wall_017" type="box" pos="0.464 0.344 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="wall"/>
    <geom name="wall_018" type="box" pos="0.586 0.344 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="wall"/>
    <geom name="wall_019" type="box" pos="0.6 0.38 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_020" type="box" pos="0.45 0.38 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_021" type="box" pos="0.4 0.38 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_022" type="box" pos="0.35 0.38 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_023" type="box" pos="0.3 0.38 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_024" type="box" pos="0.25 0.38 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_025" type="box" pos="0.2 0.38 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_026" type="box" pos="0.65 0.38 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_027" type="box" pos="0.7 0.38 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_028" type="box" pos="0.75 0.38 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_029" type="box" pos="0.8 0.38 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_030" type="box" pos="0.85 0.38 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_031" type="box" pos="0.864 0.416 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_032" type="box" pos="0.864 0.466 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_033" type="box" pos="0.186 0.416 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_034" type="box" pos="0.186 0.466 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_035" type="box" pos="0.2 0.502 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="wall"/>
    <geom name="wall_036" type="box" pos="0.25 0.502 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="wall"/>
    <geom name="wall_037" type="box" pos="0.3 0.502 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="wall"/>
    <geom name="wall_038" type="box" pos="0.35 0.502 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="wall"/>
    <geom name="wall_039" type="box" pos="0.4 0.502 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="wall"/>
    <geom name="wall_040" type="box" pos="0.45 0.502 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="wall"/>
    <geom name="wall_041" type="box" pos="0.5 0.502 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="wall"/>
    <geom name="wall_042" type="box" pos="0.55 0.502 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="wall"/>
    <geom name="wall_043" type="box" pos="0.6 0.502 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="wall"/>
    <geom name="wall_044" type="box" pos="0.65 0.502 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="wall"/>
    <geom name="wall_045" type="box" pos="0.7 0.502 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="wall"/>
    <geom name="wall_046" type="box" pos="0.75 0.502 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="wall"/>
    <geom name="wall_047" type="box" pos="0.8 0.502 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="wall"/>
    <geom name="wall_048" type="box" pos="0.85 0.502 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="wall"/>
    <!-- the other bricks and the corks: obstacles -->
    <!-- lamps: sites (rays and contacts never see them); 'lamp' is the goal -->
    <site name="lamp" type="sphere" pos="0.526 0.066 0.03" size="0.017" rgba="1 0.9 0.1 1"/>
    <light name="lamp" pos="0.526 0.066 0.08" dir="0 0 -1" diffuse="0.6 0.55 0.2" attenuation="1 0 20" castshadow="false"/>
    <site name="lamp_1" type="sphere" pos="0.83 0.442 0.03" size="0.017" rgba="1 0.9 0.1 1"/>
    <light name="lamp_1" pos="0.83 0.442 0.08" dir="0 0 -1" diffuse="0.6 0.55 0.2" attenuation="1 0 20" castshadow="false"/>
    <site name="lamp_2" type="sphere" pos="0.218 0.442 0.03" size="0.017" rgba="1 0.9 0.1 1"/>
    <light name="lamp_2" pos="0.218 0.442 0.08" dir="0 0 -1" diffuse="0.6 0.55 0.2" attenuation="1 0 20" castshadow="false"/>
  </worldbody>
</mujoco>
