<!--
  Imported from the Khepera Simulator 2.0 world maze.world by scripts/import_world.py
  (docs/KS-WORLDS.md). Bricks 52.5 x 22.5 mm, corks 18.5 mm across: sizes calibrated
  against the file's own occupancy bitmap (IoU 0.941). Geom numbers are the
  file's object order (0-based). The goal ('lamp') is - -lamp 800,800 (mm, our frame); the file has 0 lamp(s);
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
<mujoco model="ks-maze">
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
    <geom name="wall_000" type="box" pos="0.025 0.986 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_001" type="box" pos="0.025 0.013 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_002" type="box" pos="0.075 0.986 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_003" type="box" pos="0.075 0.013 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_004" type="box" pos="0.125 0.986 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_005" type="box" pos="0.125 0.013 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_006" type="box" pos="0.175 0.986 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_007" type="box" pos="0.175 0.013 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_008" type="box" pos="0.225 0.986 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_009" type="box" pos="0.225 0.013 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_010" type="box" pos="0.275 0.986 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_011" type="box" pos="0.275 0.013 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_012" type="box" pos="0.325 0.986 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_013" type="box" pos="0.325 0.013 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_014" type="box" pos="0.375 0.986 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_015" type="box" pos="0.375 0.013 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_016" type="box" pos="0.425 0.986 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_017" type="box" pos="0.425 0.013 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_018" type="box" pos="0.475 0.986 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_019" type="box" pos="0.475 0.013 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_020" type="box" pos="0.525 0.986 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_021" type="box" pos="0.525 0.013 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_022" type="box" pos="0.575 0.986 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_023" type="box" pos="0.575 0.013 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_024" type="box" pos="0.625 0.986 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_025" type="box" pos="0.625 0.013 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_026" type="box" pos="0.675 0.986 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_027" type="box" pos="0.675 0.013 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_028" type="box" pos="0.725 0.986 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_029" type="box" pos="0.725 0.013 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_030" type="box" pos="0.775 0.986 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_031" type="box" pos="0.775 0.013 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_032" type="box" pos="0.825 0.986 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_033" type="box" pos="0.825 0.013 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_034" type="box" pos="0.875 0.986 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_035" type="box" pos="0.875 0.013 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_036" type="box" pos="0.925 0.986 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_037" type="box" pos="0.925 0.013 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_038" type="box" pos="0.975 0.986 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_039" type="box" pos="0.975 0.013 0.03" size="0.02625 0.01125 0.03" material="wall"/>
    <geom name="wall_040" type="box" pos="0.01 0.95 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_041" type="box" pos="0.989 0.95 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_042" type="box" pos="0.01 0.9 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_043" type="box" pos="0.989 0.9 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_044" type="box" pos="0.01 0.85 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_045" type="box" pos="0.989 0.85 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_046" type="box" pos="0.01 0.8 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_047" type="box" pos="0.989 0.8 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_048" type="box" pos="0.01 0.75 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_049" type="box" pos="0.989 0.75 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_050" type="box" pos="0.01 0.7 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_051" type="box" pos="0.989 0.7 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_052" type="box" pos="0.01 0.65 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_053" type="box" pos="0.989 0.65 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_054" type="box" pos="0.01 0.6 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_055" type="box" pos="0.989 0.6 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_056" type="box" pos="0.01 0.55 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_057" type="box" pos="0.989 0.55 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_058" type="box" pos="0.01 0.5 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_059" type="box" pos="0.989 0.5 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_060" type="box" pos="0.01 0.45 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_061" type="box" pos="0.989 0.45 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_062" type="box" pos="0.01 0.4 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_063" type="box" pos="0.989 0.4 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_064" type="box" pos="0.01 0.35 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_065" type="box" pos="0.989 0.35 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_066" type="box" pos="0.01 0.3 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_067" type="box" pos="0.989 0.3 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_068" type="box" pos="0.01 0.25 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_069" type="box" pos="0.989 0.25 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_070" type="box" pos="0.01 0.2 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_071" type="box" pos="0.989 0.2 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_072" type="box" pos="0.01 0.15 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_073" type="box" pos="0.989 0.15 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_074" type="box" pos="0.01 0.1 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_075" type="box" pos="0.989 0.1 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_076" type="box" pos="0.01 0.05 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <geom name="wall_077" type="box" pos="0.989 0.05 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="wall"/>
    <!-- the other bricks and the corks: obstacles -->
    <geom name="brick_078" type="box" pos="0.454 0.5 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="obstacle"/>
    <geom name="brick_079" type="box" pos="0.548 0.5 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="obstacle"/>
    <geom name="brick_080" type="box" pos="0.454 0.45 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="obstacle"/>
    <geom name="brick_081" type="box" pos="0.548 0.45 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="obstacle"/>
    <geom name="brick_082" type="box" pos="0.548 0.55 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="obstacle"/>
    <geom name="brick_083" type="box" pos="0.454 0.55 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="obstacle"/>
    <geom name="brick_084" type="box" pos="0.454 0.4 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="obstacle"/>
    <geom name="brick_085" type="box" pos="0.454 0.6 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="obstacle"/>
    <geom name="brick_086" type="box" pos="0.454 0.35 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="obstacle"/>
    <geom name="brick_087" type="box" pos="0.454 0.65 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="obstacle"/>
    <geom name="brick_088" type="box" pos="0.656 0.5 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="obstacle"/>
    <geom name="brick_089" type="box" pos="0.706 0.5 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="obstacle"/>
    <geom name="brick_090" type="box" pos="0.548 0.4 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="obstacle"/>
    <geom name="brick_091" type="box" pos="0.548 0.6 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="obstacle"/>
    <geom name="brick_092" type="box" pos="0.584 0.386 0.03" size="0.02625 0.01125 0.03" material="obstacle"/>
    <geom name="brick_093" type="box" pos="0.634 0.386 0.03" size="0.02625 0.01125 0.03" material="obstacle"/>
    <geom name="brick_094" type="box" pos="0.454 0.3 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="obstacle"/>
    <geom name="brick_095" type="box" pos="0.49 0.286 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="obstacle"/>
    <geom name="brick_096" type="box" pos="0.54 0.286 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="obstacle"/>
    <geom name="brick_097" type="box" pos="0.59 0.286 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="obstacle"/>
    <geom name="brick_098" type="box" pos="0.64 0.286 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="obstacle"/>
    <geom name="brick_099" type="box" pos="0.756 0.5 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="obstacle"/>
    <geom name="brick_100" type="box" pos="0.77 0.464 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="obstacle"/>
    <geom name="brick_101" type="box" pos="0.77 0.414 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="obstacle"/>
    <geom name="brick_102" type="box" pos="0.77 0.364 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="obstacle"/>
    <geom name="brick_103" type="box" pos="0.77 0.314 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="obstacle"/>
    <geom name="brick_104" type="box" pos="0.454 0.25 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="obstacle"/>
    <geom name="brick_105" type="box" pos="0.454 0.2 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="obstacle"/>
    <geom name="brick_106" type="box" pos="0.49 0.186 0.03" size="0.02625 0.01125 0.03" material="obstacle"/>
    <geom name="brick_107" type="box" pos="0.54 0.186 0.03" size="0.02625 0.01125 0.03" material="obstacle"/>
    <geom name="brick_108" type="box" pos="0.59 0.186 0.03" size="0.02625 0.01125 0.03" material="obstacle"/>
    <geom name="brick_109" type="box" pos="0.64 0.186 0.03" size="0.02625 0.01125 0.03" material="obstacle"/>
    <geom name="brick_110" type="box" pos="0.69 0.186 0.03" size="0.02625 0.01125 0.03" material="obstacle"/>
    <geom name="brick_111" type="box" pos="0.74 0.186 0.03" size="0.02625 0.01125 0.03" material="obstacle"/>
    <geom name="brick_112" type="box" pos="0.79 0.186 0.03" size="0.02625 0.01125 0.03" material="obstacle"/>
    <geom name="brick_113" type="box" pos="0.84 0.186 0.03" size="0.02625 0.01125 0.03" material="obstacle"/>
    <geom name="brick_114" type="box" pos="0.876 0.2 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="obstacle"/>
    <geom name="brick_115" type="box" pos="0.876 0.25 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="obstacle"/>
    <geom name="brick_116" type="box" pos="0.876 0.3 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="obstacle"/>
    <geom name="brick_117" type="box" pos="0.876 0.35 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="obstacle"/>
    <geom name="brick_118" type="box" pos="0.876 0.4 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="obstacle"/>
    <geom name="brick_119" type="box" pos="0.876 0.45 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="obstacle"/>
    <geom name="brick_120" type="box" pos="0.77 0.536 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="obstacle"/>
    <geom name="brick_121" type="box" pos="0.77 0.586 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="obstacle"/>
    <geom name="brick_122" type="box" pos="0.77 0.636 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="obstacle"/>
    <geom name="brick_123" type="box" pos="0.77 0.686 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="obstacle"/>
    <geom name="brick_124" type="box" pos="0.584 0.614 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="obstacle"/>
    <geom name="brick_125" type="box" pos="0.634 0.614 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="obstacle"/>
    <geom name="brick_126" type="box" pos="0.454 0.7 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="obstacle"/>
    <geom name="brick_127" type="box" pos="0.454 0.75 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="obstacle"/>
    <geom name="brick_128" type="box" pos="0.49 0.714 0.03" size="0.02625 0.01125 0.03" material="obstacle"/>
    <geom name="brick_129" type="box" pos="0.54 0.714 0.03" size="0.02625 0.01125 0.03" material="obstacle"/>
    <geom name="brick_130" type="box" pos="0.59 0.714 0.03" size="0.02625 0.01125 0.03" material="obstacle"/>
    <geom name="brick_131" type="box" pos="0.64 0.714 0.03" size="0.02625 0.01125 0.03" material="obstacle"/>
    <geom name="brick_132" type="box" pos="0.454 0.8 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="obstacle"/>
    <geom name="brick_133" type="box" pos="0.49 0.814 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="obstacle"/>
    <geom name="brick_134" type="box" pos="0.54 0.814 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="obstacle"/>
    <geom name="brick_135" type="box" pos="0.59 0.814 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="obstacle"/>
    <geom name="brick_136" type="box" pos="0.64 0.814 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="obstacle"/>
    <geom name="brick_137" type="box" pos="0.69 0.814 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="obstacle"/>
    <geom name="brick_138" type="box" pos="0.74 0.814 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="obstacle"/>
    <geom name="brick_139" type="box" pos="0.79 0.814 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="obstacle"/>
    <geom name="brick_140" type="box" pos="0.84 0.814 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="obstacle"/>
    <geom name="brick_141" type="box" pos="0.876 0.8 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="obstacle"/>
    <geom name="brick_142" type="box" pos="0.876 0.75 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="obstacle"/>
    <geom name="brick_143" type="box" pos="0.876 0.7 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="obstacle"/>
    <geom name="brick_144" type="box" pos="0.876 0.65 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="obstacle"/>
    <geom name="brick_145" type="box" pos="0.876 0.6 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="obstacle"/>
    <geom name="brick_146" type="box" pos="0.454 0.15 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="obstacle"/>
    <geom name="brick_147" type="box" pos="0.454 0.05 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="obstacle"/>
    <geom name="brick_148" type="box" pos="0.454 0.1 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="obstacle"/>
    <geom name="brick_149" type="box" pos="0.198 0.95 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="obstacle"/>
    <geom name="brick_150" type="box" pos="0.198 0.83 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="obstacle"/>
    <geom name="brick_151" type="box" pos="0.184 0.794 0.03" size="0.02625 0.01125 0.03" material="obstacle"/>
    <geom name="brick_152" type="box" pos="0.046 0.794 0.03" size="0.02625 0.01125 0.03" material="obstacle"/>
    <geom name="brick_153" type="box" pos="0.234 0.794 0.03" size="0.02625 0.01125 0.03" material="obstacle"/>
    <geom name="brick_154" type="box" pos="0.284 0.794 0.03" size="0.02625 0.01125 0.03" material="obstacle"/>
    <geom name="brick_155" type="box" pos="0.418 0.794 0.03" size="0.02625 0.01125 0.03" material="obstacle"/>
    <geom name="brick_156" type="box" pos="0.418 0.636 0.03" size="0.02625 0.01125 0.03" material="obstacle"/>
    <geom name="brick_157" type="box" pos="0.368 0.636 0.03" size="0.02625 0.01125 0.03" material="obstacle"/>
    <geom name="brick_158" type="box" pos="0.318 0.636 0.03" size="0.02625 0.01125 0.03" material="obstacle"/>
    <geom name="brick_159" type="box" pos="0.046 0.636 0.03" size="0.02625 0.01125 0.03" material="obstacle"/>
    <geom name="brick_160" type="box" pos="0.096 0.636 0.03" size="0.02625 0.01125 0.03" material="obstacle"/>
    <geom name="brick_161" type="box" pos="0.146 0.636 0.03" size="0.02625 0.01125 0.03" material="obstacle"/>
    <geom name="brick_162" type="box" pos="0.282 0.65 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="obstacle"/>
    <geom name="brick_163" type="box" pos="0.134 0.49 0.03" size="0.02625 0.01125 0.03" euler="0 0 -135" material="obstacle"/>
    <geom name="brick_164" type="box" pos="0.168 0.518 0.03" size="0.02625 0.01125 0.03" euler="0 0 -150" material="obstacle"/>
    <geom name="brick_165" type="box" pos="0.208 0.536 0.03" size="0.02625 0.01125 0.03" euler="0 0 -164" material="obstacle"/>
    <geom name="brick_166" type="box" pos="0.254 0.542 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="obstacle"/>
    <geom name="brick_167" type="box" pos="0.106 0.456 0.03" size="0.02625 0.01125 0.03" euler="0 0 60" material="obstacle"/>
    <geom name="brick_168" type="box" pos="0.088 0.414 0.03" size="0.02625 0.01125 0.03" euler="0 0 -105" material="obstacle"/>
    <geom name="brick_169" type="box" pos="0.082 0.368 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="obstacle"/>
    <geom name="brick_170" type="box" pos="0.082 0.318 0.03" size="0.02625 0.01125 0.03" euler="0 0 -90" material="obstacle"/>
    <geom name="brick_171" type="box" pos="0.046 0.304 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="obstacle"/>
    <geom name="brick_172" type="box" pos="0.23 0.346 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="obstacle"/>
    <geom name="brick_173" type="box" pos="0.28 0.346 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="obstacle"/>
    <geom name="brick_174" type="box" pos="0.33 0.346 0.03" size="0.02625 0.01125 0.03" euler="0 0 180" material="obstacle"/>
    <geom name="brick_175" type="box" pos="0.344 0.31 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="obstacle"/>
    <geom name="brick_176" type="box" pos="0.194 0.332 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="obstacle"/>
    <geom name="brick_177" type="box" pos="0.194 0.282 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="obstacle"/>
    <geom name="brick_178" type="box" pos="0.194 0.232 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="obstacle"/>
    <geom name="brick_179" type="box" pos="0.344 0.26 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="obstacle"/>
    <geom name="brick_180" type="box" pos="0.344 0.21 0.03" size="0.02625 0.01125 0.03" euler="0 0 90" material="obstacle"/>
    <geom name="brick_181" type="box" pos="0.208 0.196 0.03" size="0.02625 0.01125 0.03" material="obstacle"/>
    <geom name="brick_182" type="box" pos="0.33 0.196 0.03" size="0.02625 0.01125 0.03" material="obstacle"/>
    <!-- lamps: sites (rays and contacts never see them); 'lamp' is the goal -->
    <site name="lamp" type="sphere" pos="0.8 0.8 0.03" size="0.017" rgba="1 0.9 0.1 1"/>
    <light name="lamp" pos="0.8 0.8 0.08" dir="0 0 -1" diffuse="0.6 0.55 0.2" attenuation="1 0 20" castshadow="false"/>
  </worldbody>
</mujoco>
