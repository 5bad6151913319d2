"""Motion calibration: the one place where MuJoCo time meets the paper's control steps.

Khepera Simulator 2.0 (the paper's simulator) moves the robot 5 mm per step at full
speed and turns it on the spot by 0.2 rad per step. Here one control step is
SUBSTEPS physics steps of TIMESTEP_S; the wheel speed is chosen so that "forward"
covers FORWARD_MM_PER_STEP. Both wheels run at the same magnitude for every action,
so a turn on the spot (wheel base 50 mm) turns by 2 * 5 / 50 = 0.2 rad per step.

Trade-off (docs/PERFORMANCE.md): one 10 ms physics step per control step is the
cheapest setting that is stable under full-speed reversals every step and keeps the
calibration within 2 %; 20 ms steps sink the wheels 4 mm into the soft floor contact
and 2 substeps double the cost of every evaluation.
The planar model (models/khepera-planar.xml, world.model: planar) has no wheels: its
actuators are velocity servos of the base at the two wheels' contact points (forward
m/s in the robot's frame) and one sideways. An action's wheel speeds, motor noise
included, become those ground speeds (motor_map), scaled so that a forward step covers
FORWARD_MM_PER_STEP and a turn 2 * FORWARD_MM_PER_STEP / WHEEL_BASE_MM, as the wheels do.
"""

import numpy as np

TIMESTEP_S = 0.01
SUBSTEPS = 1
CONTROL_PERIOD_S = TIMESTEP_S * SUBSTEPS

FORWARD_MM_PER_STEP = 5.0
WHEEL_RADIUS_MM = 6.5
WHEEL_BASE_MM = 50.0
# Measured in the empty arena (tests/test_motion.py): the soft wheel-floor contact
# creeps by about 1.2 %; this factor puts the median forward step back on 5 mm.
SLIP_COMPENSATION = 1.0117

WHEEL_SPEED_RAD_S = (
    FORWARD_MM_PER_STEP / CONTROL_PERIOD_S / WHEEL_RADIUS_MM * SLIP_COMPENSATION
)

# The paper's four actions, in its order, as (left, right) wheel directions.
FORWARD, BACK, TURN_RIGHT, TURN_LEFT = 0, 1, 2, 3
ACTION_NAMES = ("forward", "back", "turn right", "turn left")
ACTION_WHEELS = ((1.0, 1.0), (-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0))

# the robot models a run can choose (config key world.model; khepmj.world.world.ROBOT_MODELS has their files),
# and those of them driven by their wheels' motors on a floor (the free one, and the one held upright)
ROBOT_MODEL_NAMES = ("wheeled", "upright", "planar")
WHEELED_MODELS = ("wheeled", "upright")

# the planar base's wheel ground speed at the wheels' full speed: no wheel, no slip
PLANAR_SPEED_M_S = FORWARD_MM_PER_STEP / 1000.0 / CONTROL_PERIOD_S


def motor_map(model: str) -> np.ndarray:
    """(nu, 2): the model's actuator controls from the wheel speeds (left, right) in rad/s.

    wheeled and upright: the wheels themselves. planar: each wheel's ground speed (m/s, the base's forward
    velocity at the wheel's contact point; full speed covers FORWARD_MM_PER_STEP, and opposite
    speeds turn 2 * FORWARD_MM_PER_STEP / WHEEL_BASE_MM per step), and 0 sideways.
    """
    if model in WHEELED_MODELS:
        return np.eye(2)
    k = PLANAR_SPEED_M_S / WHEEL_SPEED_RAD_S
    return np.array([[k, 0.0], [0.0, k], [0.0, 0.0]])
