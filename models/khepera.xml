<!--
  Khepera I, the robot alone (no floor, no arena): khepmj.world attaches it to an
  arena with a free joint. Units are MuJoCo's (metres, kilograms, radians); the
  body frame sits on the floor under the robot's centre, x forward, y to the left.

  Sizes from Khepera Simulator 2.0 (../shared/reference): 55 mm across, 30 mm tall,
  wheel base 50 mm, wheel diameter 13 mm, about 70 g. Wheels collide as spheres
  (one contact point each on the floor: the cheapest wheel-floor contact); the two
  casters are frictionless so that traction comes from the wheels alone.
  Sensor sites are at the simulator's poses, raised above the wheel tops so that
  the rays never see the robot's own wheels; a rangefinder measures along its
  site's +z axis, so each site's z axis points the way the sensor faces.
-->
<mujoco model="khepera">
  <default>
    <default class="khepera">
      <geom rgba="0.15 0.55 0.25 1"/>
      <default class="wheel">
        <geom type="sphere" size="0.0065" mass="0.005" friction="1.0 0.005 0.0001"
              condim="3" priority="1" contype="3" conaffinity="3" rgba="0.1 0.1 0.1 1"/>
      </default>
      <default class="wheel_visual">
        <geom type="cylinder" size="0.0065 0.0015" contype="0" conaffinity="0"
              mass="0" rgba="0.1 0.1 0.1 1" group="1"/>
      </default>
      <default class="caster">
        <geom type="sphere" size="0.003" mass="0.001" condim="1" friction="0 0 0" priority="1" contype="3" conaffinity="3"
              rgba="0.6 0.6 0.6 1"/>
      </default>
      <default class="ir">
        <site type="sphere" size="0.0015" rgba="0.9 0.2 0.2 1" group="2"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="chassis" childclass="khepera">
      <!-- 55 g body: a 55 mm disc from 4 mm to 30 mm above the floor. It collides as a
           27.5 mm sphere at mid-height: against upright walls and posts it touches exactly
           where the disc does, and sphere contacts are analytic (a cylinder's needs the
           general convex solver, the most expensive part of a step against a wall) -->
      <geom name="chassis" type="sphere" size="0.0275" pos="0 0 0.017" mass="0" group="3"/>
      <!-- the disc carries the mass (and so the inertia of a disc) -->
      <geom name="chassis_visual" type="cylinder" size="0.0275 0.013" pos="0 0 0.017"
            contype="0" conaffinity="0" mass="0.055"/>
      <!-- a white mark on the front half, so videos show which way it faces -->
      <geom name="heading_mark" type="box" size="0.012 0.004 0.0005" pos="0.012 0 0.0305"
            contype="0" conaffinity="0" mass="0" rgba="1 1 1 1"/>
      <geom name="caster_front" class="caster" pos="0.020 0 0.0035"/>
      <geom name="caster_back" class="caster" pos="-0.020 0 0.0035"/>

      <body name="wheel_left" pos="0 0.025 0.0065">
        <joint name="wheel_left" type="hinge" axis="0 1 0" armature="0.000002"/>
        <geom name="wheel_left" class="wheel"/>
        <geom name="wheel_left_visual" class="wheel_visual" euler="90 0 0"/>
      </body>
      <body name="wheel_right" pos="0 -0.025 0.0065">
        <joint name="wheel_right" type="hinge" axis="0 1 0" armature="0.000002"/>
        <geom name="wheel_right" class="wheel"/>
        <geom name="wheel_right_visual" class="wheel_visual" euler="90 0 0"/>
      </body>

      <!-- the eight IR / ambient-light sensors: KS 2.0 poses, facing 90,45,0,0,-45,-90,180,180 deg -->
      <site name="ir0" class="ir" pos="0.0095 0.023 0.020" zaxis="0 1 0"/>
      <site name="ir1" class="ir" pos="0.018 0.0175 0.020" zaxis="0.70710678 0.70710678 0"/>
      <site name="ir2" class="ir" pos="0.0245 0.0055 0.020" zaxis="1 0 0"/>
      <site name="ir3" class="ir" pos="0.0245 -0.0055 0.020" zaxis="1 0 0"/>
      <site name="ir4" class="ir" pos="0.018 -0.0175 0.020" zaxis="0.70710678 -0.70710678 0"/>
      <site name="ir5" class="ir" pos="0.0095 -0.023 0.020" zaxis="0 -1 0"/>
      <site name="ir6" class="ir" pos="-0.023 -0.0095 0.020" zaxis="-1 0 0"/>
      <site name="ir7" class="ir" pos="-0.023 0.0095 0.020" zaxis="-1 0 0"/>
    </body>
  </worldbody>

  <actuator>
    <!-- wheel angular velocity targets in rad/s (khepmj.motion sets them from the action);
         the torque limit keeps reversals gentle: without it a full-speed reversal every
         step makes the 10 ms step blow up -->
    <velocity name="motor_left" joint="wheel_left" kv="0.0002" ctrlrange="-100 100" forcerange="-0.003 0.003"/>
    <velocity name="motor_right" joint="wheel_right" kv="0.0002" ctrlrange="-100 100" forcerange="-0.003 0.003"/>
  </actuator>

  <sensor>
    <!-- cutoff 0.1 m: beyond it a ray reads -1, which the IR model maps to "nothing" -->
    <rangefinder name="ir0" site="ir0" cutoff="0.1"/>
    <rangefinder name="ir1" site="ir1" cutoff="0.1"/>
    <rangefinder name="ir2" site="ir2" cutoff="0.1"/>
    <rangefinder name="ir3" site="ir3" cutoff="0.1"/>
    <rangefinder name="ir4" site="ir4" cutoff="0.1"/>
    <rangefinder name="ir5" site="ir5" cutoff="0.1"/>
    <rangefinder name="ir6" site="ir6" cutoff="0.1"/>
    <rangefinder name="ir7" site="ir7" cutoff="0.1"/>
  </sensor>
</mujoco>
