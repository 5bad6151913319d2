<!--
  Khepera I on a planar base: the chassis, mass, sensor sites and rangefinders of
  models/khepera.xml, moved by three joints (slide x, slide y, yaw hinge) instead of
  wheels on a floor. No floor contact and no gravity (khepmj.world turns it off): what
  remains of a step is the walls' contacts, the eight rays and three velocity servos.
  MuJoCo steps it about 2.5x cheaper than the wheeled model (docs/PERFORMANCE.md).

  Actuators (khepmj.motion.motor_map turns an action's wheel speeds into their controls):
  forward and lateral velocity of the base along its own x and y axes (m/s; lateral is
  always 0: a wheel does not slide sideways) and the yaw rate (rad/s), each force-limited
  to what the wheels' traction gives (so it speeds up in about 4 steps, as the wheeled
  model) with a gain low enough that the limited servo never overshoots (kv < m / dt).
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
      <!-- the disc carries the whole robot's 67 g: chassis 55 g, wheels 2 x 5 g, casters 2 x 1 g -->
      <geom name="chassis_visual" type="cylinder" size="0.0275 0.013" pos="0 0 0.017"
            contype="0" conaffinity="0" mass="0.067"/>
      <geom name="heading_mark" type="box" size="0.012 0.004 0.0005" pos="0.012 0 0.0305"
            contype="0" conaffinity="0" mass="0" rgba="1 1 1 1"/>
      <geom name="wheel_left_visual" class="wheel_visual" pos="0 0.025 0.0065" euler="90 0 0"/>
      <geom name="wheel_right_visual" class="wheel_visual" pos="0 -0.025 0.0065" euler="90 0 0"/>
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
    <!-- force limits: what the wheels' traction gives the wheeled model (two 0.003 N m motors
         on 6.5 mm wheels: 0.92 N forward, 0.023 N m about the centre; sideways the wheels'
         friction, 1 x 67 g x g = 0.66 N), so that it speeds up, turns and pushes against a
         wall as the wheeled robot does -->
    <velocity name="forward" site="base" gear="1 0 0 0 0 0" kv="5" forcerange="-0.92 0.92"/>
    <velocity name="lateral" site="base" gear="0 1 0 0 0 0" kv="5" forcerange="-0.66 0.66"/>
    <velocity name="turn" joint="yaw" kv="0.002" forcerange="-0.023 0.023"/>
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
