<!--
  Khepera I on a planar base: the chassis, mass, sensor sites and rangefinders of
  models/khepera.xml, moved by three joints (slide x, slide y, yaw hinge) instead of
  wheels on a floor. No floor contact and no gravity (khepmj.world turns it off): what
  remains of a step is the walls' contacts, the eight rays and three velocity servos.
  MuJoCo steps it about 2.5x cheaper than the wheeled model (docs/PERFORMANCE.md).

  Actuators (khepmj.motion.motor_map turns an action's wheel speeds into their controls):
  the base's forward velocity at each wheel's contact point (m/s, the wheel's ground speed:
  together they set the base's speed and yaw rate, as a differential drive) and its
  sideways velocity (always 0: a wheel does not slide sideways), each force-limited to
  what the wheeled model's motors and floor give, so that it speeds up, turns and coasts
  as the wheeled robot does.
  Units: metres, kilograms, radians; body frame on the floor under the centre, x forward.
-->
<mujoco model="khepera">
  <default>
    <default class="khepera">
      <geom rgba="0.15 0.55 0.25 1"/>
      <default class="wheel_visual">
        <geom type="cylinder" size="0.0065 0.0015" contype="0" conaffinity="0"
              mass="0" rgba="0.1 0.1 0.1 1" group="1"/>
      </default>
      <default class="ir">
        <site type="sphere" size="0.0015" rgba="0.9 0.2 0.2 1" group="2"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="chassis" childclass="khepera">
      <joint name="x" type="slide" axis="1 0 0"/>
      <joint name="y" type="slide" axis="0 1 0"/>
      <joint name="yaw" type="hinge" axis="0 0 1"/>
      <!-- the wheeled model's collision sphere and friction, stiff, with a 1 mm margin: a
           full-speed hit (5 mm a step) presses it under 2 mm into a wall, and pushing on it
           rests 1 mm short of it (IR reads touching). With the wall's friction it turns to face
           a wall it meets at an angle and stops there, as the wheeled robot does; frictionless,
           it slid along walls, and controllers evolved on it did not transfer (docs/MODEL.md) -->
      <geom name="chassis" type="sphere" size="0.0275" pos="0 0 0.017" mass="0" group="3"
            condim="3" friction="1 0.005 0.0001" priority="1" solimp="0.99 0.999 0.001" margin="0.001"/>
      <!-- the wheeled robot's 67 g; the yaw inertia of its disc, wheels and casters (2.8e-5)
           plus what its spinning wheels and motors add to a turn, fitted to its response
           (260 rad/s^2 from rest at full turn) -->
      <inertial pos="0 0 0.015" mass="0.067" diaginertia="2.1e-5 1.6e-5 3.44e-5"/>
      <geom name="chassis_visual" type="cylinder" size="0.0275 0.013" pos="0 0 0.017"
            contype="0" conaffinity="0" mass="0"/>
      <geom name="caster_front" type="sphere" size="0.003" pos="0.020 0 0.0035" contype="0" conaffinity="0"
            mass="0" rgba="0.6 0.6 0.6 1"/>
      <geom name="caster_back" type="sphere" size="0.003" pos="-0.020 0 0.0035" contype="0" conaffinity="0"
            mass="0" rgba="0.6 0.6 0.6 1"/>
      <geom name="heading_mark" type="box" size="0.012 0.004 0.0005" pos="0.012 0 0.0305"
            contype="0" conaffinity="0" mass="0" rgba="1 1 1 1"/>
      <geom name="wheel_left_visual" class="wheel_visual" pos="0 0.025 0.0065" euler="90 0 0"/>
      <geom name="wheel_right_visual" class="wheel_visual" pos="0 -0.025 0.0065" euler="90 0 0"/>
      <!-- where the wheels touch the floor: each wheel's servo pushes the base along x there -->
      <site name="wheel_left" pos="0 0.025 0" size="0.001" group="4"/>
      <site name="wheel_right" pos="0 -0.025 0" size="0.001" group="4"/>
      <site name="base" pos="0 0 0" size="0.001" group="4"/>

      <!-- the eight IR / ambient-light sensors, as in khepera.xml -->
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
    <!-- a wheel's ground speed (m/s) at its contact point, along the robot's x, force-limited
         to what the wheeled model's motor and floor give it (fitted to its response: 5 m/s^2
         from rest, 260 rad/s^2 turning, both saturated wheels pulling opposite ways in a turn);
         kv below the mass a wheel moves over dt, so a limited servo never overshoots. The
         lateral servo is the wheels' sideways grip (friction 1 x 67 g x g = 0.66 N) -->
    <velocity name="left" site="wheel_left" gear="1 0 0 0 0 0" kv="2" forcerange="-0.18 0.18"/>
    <velocity name="right" site="wheel_right" gear="1 0 0 0 0 0" kv="2" forcerange="-0.18 0.18"/>
    <velocity name="lateral" site="base" gear="0 1 0 0 0 0" kv="5" forcerange="-0.66 0.66"/>
  </actuator>

  <sensor>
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
