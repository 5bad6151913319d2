#!/usr/bin/env python3
"""How do the robot models differ where a controller fails? The evidence behind docs/MODEL.md's
"Why the planar robot fails more", "Where the planar base loses" and "Pressed into a face, only the
wheeled robot keeps moving".

Eight measurements, all but the fourth and seventh noise-free so that only the physics differs:

1. **Pinned.** Each best controller of a study's cells of one method, tested from the paper's 100
   start points on each robot model (one trial, motor and sensor noise off): the success rate, and
   over the failed episodes the share of control steps in which the robot neither moved 0.5 mm nor
   turned 0.01 rad (pinned), and the share within 40 mm of a wall or obstacle.
2. **Backing into a wall.** A robot on arena/empty.xml backed for 100 steps into the +x wall from
   angles between its rear and the wall's normal: where its heading settles against the wall.
3. **How it meets the wall.** The same backing, stepped in MuJoCo directly: the share of the steps
   in which the chassis touches the wall, and for the robots on wheels the share of those in which a
   wheel is off the floor, the largest pitch (the upright robot and the planar base cannot tip) and
   the wheels' median spin.
   `--variant` repeats it, and a spin-up from rest, for the wheeled robot with some of its physical
   settings changed (VARIANTS): which of them makes it tip?
4. **Stuck, with noise.** Each best controller from the 100 start points on each robot with the
   test's motor and sensor noise on (`--trials`, default 3, test seed 0): the share of episodes that reach the
   light, that end stuck (their last STUCK_STEPS steps within STUCK_MM and STUCK_RAD: noise that
   cannot free the robot), and that fail otherwise; and for the stuck ones, the centre's clearance
   to the nearest face and the heading's angle to that face's normal at the end.
5. **Where paths part.** With the noise off, per episode of measurement 1: do two models' paths of
   one controller first part (PART_MM) in free space or by a face, and does the outcome differ?
6. **Free space.** On the open floor, noise off: the robot's body-frame step (mm) and turn (rad) in
   the first steps after each change of action, from the first action's steady state.
7. **Into a stall point at an angle.** The STALL_POINTS places where most of the planar base's stuck
   episodes of measurement 4 end: each best controller started APPROACH_MM out from each along its
   face's normal, headed square to the face (the end it was stuck with toward it) and APPROACH_DEG off
   square, APPROACH_TRIALS noise seeds each, on every robot: the share of episodes that end stuck
   (their last APPROACH_STUCK_STEPS steps). Which robots stall when they meet the face a few degrees
   off square, and which only when they meet it exactly square?
8. **Turning off a wall.** Noise off, on arena/empty.xml: the turn (rad) of each of the first
   TURN_STEPS steps of "turn left", after PRESS_STEPS steps driving square into a wall, and from rest
   on the open floor. Does a robot pressed into a wall turn off it as it turns in the open?

    python research/model_failures.py studies/paper --method 2 --json docs/model-failures.json
    python research/model_failures.py --variant motor_limit=0.0015 --variant chassis_height_mm=6.5,wall_friction=0
"""

import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import numpy as np  # noqa: E402

from khepmj.cli.common import Parser, json_output, make_parent, refuse_existing, run, settings  # noqa: E402
from khepmj.errors import KhepmjError  # noqa: E402
from khepmj.world.motion import ROBOT_MODEL_NAMES  # noqa: E402

MODELS = ROBOT_MODEL_NAMES
PINNED_MM, PINNED_RAD = 0.5, 0.01
NEAR_WALL_MM = 40.0
BACK_ANGLES_DEG = (0, 1, 3, 10, 20, 30, 40)
BACK_STEPS = 100
STUCK_STEPS, STUCK_MM, STUCK_RAD = 300, 5.0, 0.1
PAIRS = (("wheeled", "upright"), ("wheeled", "planar"), ("upright", "planar"))
STALL_POINTS, STALL_CELL_MM = 3, 10.0  # measurement 7: stuck places pooled on a 10 mm grid
APPROACH_MM, APPROACH_STEPS, APPROACH_STUCK_STEPS, APPROACH_TRIALS = 40.0, 400, 200, 10
APPROACH_DEG = (-20, -10, -5, -2, 0, 2, 5, 10, 20)
PRESS_STEPS, TURN_STEPS = 40, 16  # measurement 8
# two paths have parted once PART_MM apart; a robot touches a face within TOUCH_MM of its centre (the
# chassis' 27.5 mm and 2.5 mm of play)
PART_MM, TOUCH_MM, PART_LOOKBACK = 5.0, 30.0, 20
AFTER_CHANGE_STEPS = 8  # steps recorded after a change of action (free space)
WHEELS = ("wheel_left", "wheel_right")  # the wheeled robot's wheel bodies, joints and geoms, in actuator order
# the wheeled model's settings a --variant may change: (what it is and the values accepted, the lowest
# value, whether the lowest itself is accepted, the highest accepted, the model's own value)
INF = float("inf")
VARIANTS = {
    "motor_limit": ("the wheel motors' torque limit, N m, above 0", 0.0, False, INF, 0.003),
    "chassis_height_mm": ("the height of the chassis collision sphere's centre (where it meets walls), mm, "
                          "above 0", 0.0, False, INF, 17.0),
    "wall_friction": ("the sliding friction of the chassis against walls and obstacles, 0 or more", 0.0, True, INF,
                      1.0),
    "wall_timeconst_s": ("the time constant of the chassis' contacts (solref), s, 0.02 (two time steps) or more",
                         0.02, True, INF, 0.02),
    # 0: the wheels' servo torques are applied from outside the robot, so the chassis feels no reaction
    "motor_reaction": ("1 (the motors push back on the chassis) or 0 (they do not)", 0.0, True, 1.0, 1.0),
    # the casters' mass (1 g each) stays where it was: the probe moves their contacts only
    "caster_x_mm": ("how far the casters sit before and behind the axle, mm, above 0 and at most 24.5 (inside "
                    "the chassis)", 0.0, False, 24.5, 20.0),
    "caster_clearance_mm": ("the casters' gap to the floor at rest, mm, 0 to 3", 0.0, True, 3.0, 0.5),
    "wheel_friction": ("the wheels' sliding friction on the floor, above 0", 0.0, False, INF, 1.0),
    "armature": ("the wheel joints' armature (the motors' reflected inertia), kg m^2, 0 or more", 0.0, True, INF,
                 2e-6),
    # off the motion calibration by design: how hard the robot meets the wall
    "wheel_speed": ("the wheels' target speed as a share of the calibrated one (5 mm a step), above 0 and at "
                    "most 1", 0.0, False, 1.0, 1.0),
}


def parse(argv=None):
    p = Parser(description=__doc__)
    p.add_argument("study", type=Path, nargs="?",
                   help="a study folder (its cells' best.npz are tested); without one, only --variant")
    p.add_argument("--method", type=int, default=2, help="the method whose cells are tested (default 2)")
    p.add_argument("--arena", default="paper", help="the arena of the success test (default paper)")
    p.add_argument("--variant", action="append", default=[], metavar="KEY=VALUE[,KEY=VALUE]",
                   help="also probe the wheeled robot with these settings changed (repeatable; keys: "
                        + ", ".join(VARIANTS) + ")")
    p.add_argument("--trials", type=int, default=3,
                   help="trials from each start point of the stuck measurement, with noise (default 3)")
    json_output(p, "write the figures to this file")
    args = p.parse_args(argv)
    refuse_existing([("--json", args.json)], args.force)  # before the work, not after
    if args.study is None and not args.variant:
        raise KhepmjError("give a study folder, --variant, or both")
    args.variant = [settings(text, VARIANTS, flags=("motor_reaction",)) for text in args.variant]
    if args.trials < 1:
        raise KhepmjError(f"--trials {args.trials}: give 1 or more")
    return args


def wheeled_world(changes: dict[str, float] | None = None):
    """World("empty") with the wheeled robot's settings in `changes` (VARIANTS) replaced, and the wheel
    servos' (kv, torque limit) where they act from outside the robot (motor_reaction 0), else None."""
    from khepmj.world.world import ROBOT_PREFIX, World

    world = World("empty")
    m = world.model
    chassis = m.geom(ROBOT_PREFIX + "chassis").id
    for key, value in (changes or {}).items():
        if key == "motor_limit":
            m.actuator_forcerange[:] = [-value, value]
        elif key == "chassis_height_mm":
            m.geom_pos[chassis, 2] = value / 1000.0
        elif key == "wall_friction":  # the chassis' friction decides its contacts: it has the higher priority
            m.geom_priority[chassis] = m.geom_priority.max() + 1
            m.geom_friction[chassis, 0] = value
        elif key == "wall_timeconst_s":
            m.geom_solref[chassis, 0] = value
        elif key in ("caster_x_mm", "caster_clearance_mm"):
            for name, side in (("caster_front", 1.0), ("caster_back", -1.0)):
                g = m.geom(ROBOT_PREFIX + name).id
                if key == "caster_x_mm":
                    m.geom_pos[g, 0] = side * value / 1000.0
                else:
                    m.geom_pos[g, 2] = m.geom_size[g, 0] + value / 1000.0
        elif key == "wheel_friction":  # the wheels have the higher priority against the floor
            for name in WHEELS:
                m.geom_friction[m.geom(ROBOT_PREFIX + name).id, 0] = value
        elif key == "armature":
            for name in WHEELS:
                m.dof_armature[m.joint(ROBOT_PREFIX + name).dofadr[0]] = value
    servo = None
    if (changes or {}).get("motor_reaction", 1.0) == 0.0:
        servo = (m.actuator_gainprm[:, 0].copy(), m.actuator_forcerange[:, 1].copy())
        m.actuator_gainprm[:, 0] = m.actuator_biasprm[:, 2] = 0.0  # the actuators do nothing
    return world, servo


def drive(world, d, ctrl, servo=None) -> None:
    """One physics step under the actuator controls `ctrl`; with `servo` (kv, torque limit), the wheel
    servos' torques (the same law and limit) act on the wheels from outside the robot instead."""
    import mujoco

    from khepmj.world.world import ROBOT_PREFIX

    m = world.model
    d.ctrl[:] = ctrl
    if servo is not None:
        mujoco.mj_kinematics(m, d)
        for a, name in enumerate(WHEELS):
            tau = np.clip(servo[0][a] * (ctrl[a] - d.qvel[m.joint(ROBOT_PREFIX + name).dofadr[0]]),
                          -servo[1][a], servo[1][a])
            body = m.body(ROBOT_PREFIX + name).id
            d.xfrc_applied[body, 3:6] = tau * d.xmat[body].reshape(3, 3)[:, 1]  # about the wheel's axle
    mujoco.mj_step(m, d)


def place(world, d, x_mm: float, y_mm: float, heading: float) -> None:
    """Reset `d` and stand the robot at (x, y) mm with this heading (rad): how each probe here starts."""
    import mujoco

    mujoco.mj_resetData(world.model, d)
    q = world.base_qpos
    d.qpos[q:q + world.pose_nq] = world.pose_qpos(x_mm, y_mm, heading)


def action_ctrl(world, action: int, speed: float = 1.0) -> np.ndarray:
    """The actuator controls of one of the paper's actions, noise off, at `speed` times the calibrated wheel
    speed."""
    from khepmj.world import motion

    return world.motor_ctrl(np.array([motion.ACTION_WHEELS[action]]) * motion.WHEEL_SPEED_RAD_S * speed)[0]


def pinned(world, outcomes) -> dict:
    """Over the failed episodes: share of steps pinned and share near an obstacle."""
    fails = np.nonzero(~outcomes.reached)[0]
    still, near = [], []
    for i in fails:
        path = outcomes.trajectories[i]
        moved = np.hypot(*np.diff(path[:, :2], axis=0).T)
        turned = np.abs(np.diff(np.unwrap(path[:, 2])))
        still.append(float(((moved < PINNED_MM) & (turned < PINNED_RAD)).mean()))
        near.append(float((world.clearance_mm(path[:, 0], path[:, 1]) < NEAR_WALL_MM).mean()))
    return {"success_rate": float(outcomes.reached.mean()), "failures": int(len(fails)),
            "pinned_share": float(np.mean(still)) if still else 0.0,
            "near_wall_share": float(np.mean(near)) if near else 0.0}


def parting(world, first, second) -> dict:
    """Episode by episode (the same start and noise), where two models' paths of one controller first lie
    more than PART_MM apart: in free space, or after the first robot came within TOUCH_MM of a face in the
    last PART_LOOKBACK steps; and in how many episodes one reaches the light and the other does not."""
    free = near = never = 0
    for a, b in zip(first.trajectories, second.trajectories):
        n = min(len(a), len(b))
        apart = np.nonzero(np.hypot(a[:n, 0] - b[:n, 0], a[:n, 1] - b[:n, 1]) > PART_MM)[0]
        if not len(apart):
            never += 1
            continue
        k = int(apart[0])
        lately = a[max(0, k - PART_LOOKBACK):k + 1]
        if (world.clearance_mm(lately[:, 0], lately[:, 1]) < TOUCH_MM).any():
            near += 1
        else:
            free += 1
    return {"episodes": len(first.reached), "in_free_space": free, "near_a_face": near, "never": never,
            "outcome_differs": int((first.reached != second.reached).sum())}


def tail_motion(path, steps: int) -> tuple[float, float]:
    """Over a path's last `steps` steps: the farthest the robot stood from where it ends (mm), and the
    range its heading swept (rad)."""
    tail = path[-steps:]
    return (float(np.hypot(tail[:, 0] - tail[-1, 0], tail[:, 1] - tail[-1, 1]).max()),
            float(np.ptp(np.unwrap(tail[:, 2]))))


def ends_stuck(path, steps: int = STUCK_STEPS) -> bool:
    """Whether a path's last `steps` steps stay within STUCK_MM and STUCK_RAD of where it ends."""
    moved, turned = tail_motion(path, steps)
    return len(path) > steps and moved < STUCK_MM and turned < STUCK_RAD


def face_normal(world, x: float, y: float) -> tuple[float, float]:
    """The clearance (mm) at (x, y) and the direction (rad) away from the nearest face: its gradient."""
    e = 1.0
    c = world.clearance_mm(np.array([x, x + e, x - e, x, x]), np.array([y, y, y, y + e, y - e]))
    return float(c[0]), float(np.arctan2(c[3] - c[4], c[1] - c[2]))


def stuck(world, outcomes) -> dict:
    """Episodes reached, stuck at the end (the last STUCK_STEPS steps within STUCK_MM and STUCK_RAD),
    or failed otherwise; and per stuck episode the centre's clearance (mm) to the nearest face and the
    heading's angle (degrees, 0: the rear square on it, 180: the front) to that face's outward normal, and
    where it stands (x, y mm)."""
    reached = int(outcomes.reached.sum())
    poses = []
    for i in np.nonzero(~outcomes.reached)[0]:
        path = outcomes.trajectories[i]
        x, y, heading = path[-1]
        if ends_stuck(path):
            c, away = face_normal(world, x, y)
            poses.append([round(float(c), 2),
                          round(abs(float(np.degrees((heading - away + np.pi) % (2 * np.pi) - np.pi))), 2),
                          round(float(x), 1), round(float(y), 1)])
    n = len(outcomes.reached)
    return {"episodes": n, "reached": reached, "stuck": len(poses), "other_failures": n - reached - len(poses),
            "stuck_poses": poses}


def turn_off_wall(model: str) -> dict:
    """Noise off, arena/empty.xml: the turn (rad) of each of the first TURN_STEPS steps of "turn left" after
    PRESS_STEPS steps driving forward square into the east wall (from 60 mm off it), and from rest in the
    middle of the floor."""
    import mujoco

    from khepmj.world import motion
    from khepmj.world.world import World

    world = World("empty", model=model)
    d = mujoco.MjData(world.model)
    out = {}
    for key, x, press in (("after_pressing", 1000.0 - 60.0, PRESS_STEPS), ("from_rest", 500.0, 0)):
        place(world, d, x, 500.0, 0.0)
        turns = []
        for k in range(press + TURN_STEPS):
            h0 = world.poses(d.qpos[None])[2][0]
            drive(world, d, action_ctrl(world, motion.FORWARD if k < press else motion.TURN_LEFT))
            if k >= press:
                turns.append(round(float((world.poses(d.qpos[None])[2][0] - h0 + np.pi) % (2 * np.pi) - np.pi), 4))
        out[key] = turns
    return out


def transitions(model: str, before: int = 20) -> dict:
    """Open floor, noise off: from `before` steps of one action, the body-frame step (mm) and turn (rad)
    of each of the first AFTER_CHANGE_STEPS steps of another, keyed "first>second" by action name."""
    import mujoco

    from khepmj.world import motion
    from khepmj.world.world import World

    world = World("empty", model=model)
    d = mujoco.MjData(world.model)
    out = {}
    for a, b in ((a, b) for a in range(4) for b in range(4) if a != b):
        place(world, d, 500.0, 500.0, 0.0)
        steps = []
        for k in range(before + AFTER_CHANGE_STEPS):
            x0, y0, h0 = (v[0] for v in world.poses(d.qpos[None]))
            drive(world, d, action_ctrl(world, a if k < before else b))
            x1, y1, h1 = (v[0] for v in world.poses(d.qpos[None]))
            if k >= before:
                steps.append([round(float((x1 - x0) * np.cos(h0) + (y1 - y0) * np.sin(h0)), 3),
                              round(float((h1 - h0 + np.pi) % (2 * np.pi) - np.pi), 4)])
        out[f"{motion.ACTION_NAMES[a]}>{motion.ACTION_NAMES[b]}"] = steps
    return out


def transition_gaps(models=MODELS) -> dict:
    """Per model, its steps after each change of action and its largest gap to each other model's step
    (mm) and turn (rad) over all of them."""
    steps = {m: transitions(m) for m in models}
    keys = list(steps[models[0]])
    out = {}
    for model in models:
        out[model] = {"after_change": steps[model]}
        for other in models:
            if other != model:
                diff = np.abs(np.array([steps[model][k] for k in keys]) - np.array([steps[other][k] for k in keys]))
                out[model][f"gap_to_{other}"] = {"step_mm": round(float(diff[..., 0].max()), 3),
                                                 "turn_rad": round(float(diff[..., 1].max()), 4)}
    return out


def backing(model: str) -> list[float]:
    """Degrees from perpendicular at which a robot backed into a wall settles, per start angle."""
    from khepmj.sim import controller
    from khepmj.sim.simulator import BatchSimulator, Jobs, LockstepBatch
    from khepmj.world.world import World

    sim = BatchSimulator(World("empty", model=model), threads=1, noise=False)
    angles = np.radians(BACK_ANGLES_DEG)
    n = len(angles)
    jobs = Jobs.make(np.zeros(n, int), np.full(n, 900.0), np.full(n, 500.0), np.pi - angles, np.arange(n))
    batch = LockstepBatch(sim, None, None, jobs)
    for _ in range(BACK_STEPS):
        batch.apply(controller.wheel_speeds(np.full(n, 1), None))  # action 1: back
    off = (batch.pose_array()[:, 2] % (2 * np.pi)) - np.pi  # the rear's angle to the wall's normal
    return [round(float(np.degrees(-a)), 2) for a in off]


def bouncing(model: str, changes: dict[str, float] | None = None) -> dict:
    """Per start angle of the backing probe: share of steps touching the wall; for wheels, the share
    of those with a wheel off the floor, the largest pitch (degrees) and the wheels' median spin in
    them (rad/s); the lowest and highest angle (degrees) of the rear to the wall's normal over the
    steps. `changes` (VARIANTS) alter the wheeled model."""
    import mujoco

    from khepmj.world.motion import BACK, WHEELED_MODELS
    from khepmj.world.world import ROBOT_PREFIX, World

    if changes and model != "wheeled":
        raise ValueError("VARIANTS are the wheeled model's settings")
    world, servo = wheeled_world(changes) if model == "wheeled" else (World("empty", model=model), None)
    m = world.model
    d = mujoco.MjData(m)
    chassis = m.geom(ROBOT_PREFIX + "chassis").id
    names = WHEELS if model in WHEELED_MODELS else ()
    wheels = {m.geom(ROBOT_PREFIX + n).id for n in names}
    wheel_dofs = [m.joint(ROBOT_PREFIX + n).dofadr[0] for n in names]
    back = action_ctrl(world, BACK, (changes or {}).get("wheel_speed", 1.0))
    rows = {"wall_share": [], "wheel_off_share": [], "max_pitch_deg": [], "heading_range_deg": [],
            "wheel_spin_rad_s": []}
    for deg in BACK_ANGLES_DEG:
        place(world, d, 900.0, 500.0, np.pi - np.radians(deg))
        at_wall = off = 0
        pitch = 0.0
        spin = []  # the wheels' mean |speed| in the steps touching the wall
        offsets = []  # the rear's angle to the wall's normal, degrees, after each step
        for _ in range(BACK_STEPS):
            drive(world, d, back, servo)
            touching = {g for c in d.contact[:d.ncon] for g in (c.geom1, c.geom2)}
            floor = {g for c in d.contact[:d.ncon] if chassis not in (c.geom1, c.geom2)
                     for g in (c.geom1, c.geom2)}
            if chassis in touching:
                at_wall += 1
                off += not wheels <= floor
                spin.append(float(np.abs(d.qvel[wheel_dofs]).mean()) if wheel_dofs else 0.0)
            heading = world.poses(d.qpos[None])[2][0]
            offsets.append(-float(np.degrees((heading % (2 * np.pi)) - np.pi)))
            if model == "wheeled":  # the others have no pitch joint
                w, x, y, z = d.qpos[world.base_qpos + 3:world.base_qpos + 7]
                pitch = max(pitch, abs(float(np.degrees(np.arcsin(np.clip(2 * (w * y - z * x), -1, 1))))))
        rows["wall_share"].append(round(at_wall / BACK_STEPS, 2))
        rows["wheel_off_share"].append(round(off / at_wall, 2) if at_wall else 0.0)
        rows["max_pitch_deg"].append(round(pitch, 2))
        rows["heading_range_deg"].append([round(min(offsets), 2), round(max(offsets), 2)])
        rows["wheel_spin_rad_s"].append(round(float(np.median(spin)), 1) if spin else 0.0)
    return rows


def print_bouncing(label: str, bounce: dict) -> None:
    print(f"{label}: touches the wall in {bounce['wall_share']} of the steps, a wheel off the floor in "
          f"{bounce['wheel_off_share']} of those, pitch up to {bounce['max_pitch_deg']} deg, wheels spinning "
          f"at {bounce['wheel_spin_rad_s']} rad/s, heading between {bounce['heading_range_deg']} deg")


def spin_up(changes: dict[str, float] | None = None, steps: int = 40) -> dict:
    """The wheeled robot (with `changes`, VARIANTS) forward from rest on the open floor, noise off: the
    control steps until one covers 0.9 of FORWARD_MM_PER_STEP, and the median step after the first five (mm)."""
    import mujoco

    from khepmj.world.motion import FORWARD, FORWARD_MM_PER_STEP

    world, servo = wheeled_world(changes)
    d = mujoco.MjData(world.model)
    place(world, d, 500.0, 500.0, 0.0)
    forward = action_ctrl(world, FORWARD, (changes or {}).get("wheel_speed", 1.0))
    xy = []
    for _ in range(steps + 1):
        xy.append([float(v[0]) for v in world.poses(d.qpos[None])[:2]])
        drive(world, d, forward, servo)
    step = np.hypot(*np.diff(np.array(xy), axis=0).T)
    fast = np.nonzero(step > 0.9 * FORWARD_MM_PER_STEP)[0]
    return {"steps_to_full_speed": int(fast[0]) + 1 if len(fast) else None,
            "median_step_mm": round(float(np.median(step[5:])), 2)}


def variants(changes: list[dict[str, float]]) -> list[dict]:
    """The wall probe and the spin-up of the wheeled robot with each set of changes (VARIANTS)."""
    out = []
    for change in changes:
        row = {"changes": change} | bouncing("wheeled", change) | spin_up(change)
        out.append(row)
        label = ", ".join(f"{k}={v:g}" for k, v in change.items())
        print_bouncing(f"wheeled, {label} (from rest, 0.9 of a full step after {row['steps_to_full_speed']} steps; "
                       f"median step {row['median_step_mm']} mm), backed in from {list(BACK_ANGLES_DEG)} deg", row)
    return out


def main(argv=None):
    args = parse(argv)
    if args.study is None:
        rows = variants(args.variant)
        if args.json:
            make_parent(args.json).write_text(json.dumps({"back_angles_deg": list(BACK_ANGLES_DEG), "noise": False,
                                             "variants": rows}, indent=1) + "\n")
        return 0
    from khepmj.sim.protocol import test_jobs
    from khepmj.sim.simulator import BatchSimulator
    from khepmj.world.world import World

    cells = best_controllers(args.study, args.method)
    worlds = {m: World(args.arena, model=m) for m in MODELS}
    sims = {m: BatchSimulator(w, threads=1, noise=False) for m, w in worlds.items()}
    rows = []
    for name, genome in cells:
        row, outs = {"cell": name}, {}
        for m, sim in sims.items():
            outs[m] = sim.evaluate(genome[None], test_jobs(worlds[m], 1, 0, goal_radius_mm=sim.goal_radius_mm),
                                   trajectory=True)
            row[m] = pinned(worlds[m], outs[m])
        row["parting"] = {f"{a}-{b}": parting(worlds[a], outs[a], outs[b]) for a, b in PAIRS}
        rows.append(row)
        print(f"{row['cell']}: " + "  ".join(
            f"{m} {row[m]['success_rate']:.2f} (failures pinned {row[m]['pinned_share']:.2f}, near a wall "
            f"{row[m]['near_wall_share']:.2f})" for m in MODELS), flush=True)
    summary = {m: {k: float(np.median([r[m][k] for r in rows])) for k in ("success_rate", "pinned_share",
                                                                          "near_wall_share")} for m in MODELS}
    parted = {pair: {k: sum(r["parting"][pair][k] for r in rows) for k in rows[0]["parting"][pair]}
              for pair in rows[0]["parting"]}
    for pair, t in parted.items():
        print(f"{pair}, noise off, of {t['episodes']} episodes: paths part in free space in {t['in_free_space']}, "
              f"near a face in {t['near_a_face']}, never in {t['never']}; the outcome differs in "
              f"{t['outcome_differs']}")
    back = {m: backing(m) for m in MODELS}
    bounce = {m: bouncing(m) for m in MODELS}
    print("median over cells: " + "  ".join(
        f"{m} success {summary[m]['success_rate']:.2f}, pinned {summary[m]['pinned_share']:.2f}, near a wall "
        f"{summary[m]['near_wall_share']:.2f}" for m in MODELS))
    for m in MODELS:
        print_bouncing(f"backed into a wall from {list(BACK_ANGLES_DEG)} deg, {m} settles at {back[m]} deg", bounce[m])
    for sim in sims.values():
        sim.close()
    noisy = stuck_rows(cells, worlds, args.trials)
    points = stall_points(worlds["planar"], [p for r in noisy["cells"] for p in r["planar"]["stuck_poses"]])
    into = approaches(cells, worlds, points)
    free = transition_gaps()
    turning = {m: turn_off_wall(m) for m in MODELS}
    for m, t in turning.items():
        print(f"{m} turning left, rad a step: after {PRESS_STEPS} steps pressed into a wall {t['after_pressing']}, "
              f"from rest {t['from_rest']}")
    print("free space, the largest gap between two models' step and turn after a change of action: " + "  ".join(
        f"{a}-{b} {free[a][f'gap_to_{b}']['step_mm']} mm, {free[a][f'gap_to_{b}']['turn_rad']} rad"
        for a, b in PAIRS))
    changed = variants(args.variant)
    if args.json:
        make_parent(args.json).write_text(json.dumps({
                                         "study": str(args.study), "method": args.method, "arena": args.arena,
                                         "noise": False, "trials": 1, "cells": rows, "median": summary,
                                         "back_angles_deg": list(BACK_ANGLES_DEG), "backed_settles_deg": back,
                                         "backed_contact": bounce, "parting": parted, "stuck_with_noise": noisy,
                                         "free_space": free, "into_stall_points": into, "turn_off_wall": turning,
                                         "variants": changed},
                                        indent=1) + "\n")
    return 0


def best_controllers(study: Path, method: int) -> list:
    """(cell name, best genome) of each finished cell of `method` in a study folder, by seed."""
    from khepmj.study.folder import finished_cells

    cells = []
    for m, _, path in finished_cells(study):
        if m == method:
            with np.load(path / "best.npz", allow_pickle=False) as a:
                cells.append((path.name, a["genome"]))
    if not cells:
        raise KhepmjError(f"{study}: no finished cells of method {method} (m{method}-sK with best.npz and "
                          "success.json)")
    return cells


def stall_points(world, poses, k: int = STALL_POINTS) -> list[list[float]]:
    """The k places where most of `poses` (stuck poses as `stuck` gives them) end, pooled on a STALL_CELL_MM
    grid, most first: [x, y, heading] each, the median place of its cell and the heading square to the nearest
    face with the robot's rear on it (if most of the cell's episodes stuck rear on) or its front."""
    cells: dict[tuple, list] = {}
    for _, angle, x, y in poses:
        cells.setdefault((round(x / STALL_CELL_MM), round(y / STALL_CELL_MM)), []).append((x, y, angle < 90))
    points = []
    for members in sorted(cells.values(), key=len, reverse=True)[:k]:
        x, y = (float(np.median([m[i] for m in members])) for i in (0, 1))
        _, away = face_normal(world, x, y)
        rear = sum(m[2] for m in members) * 2 >= len(members)
        heading = away if rear else (away + 2 * np.pi) % (2 * np.pi) - np.pi  # the front on it: turned round
        points.append([round(x, 1), round(y, 1), round(float(heading), 4)])
    return points


def approaches(cells, worlds, points, trials: int = APPROACH_TRIALS) -> dict:
    """Each (name, genome) started APPROACH_MM out from each stall point ([x, y, heading] square to its face)
    along the face's normal, APPROACH_DEG off that heading, `trials` noise seeds (1, 2, ...) each, on each
    robot: the share of its episodes that end stuck (the last APPROACH_STUCK_STEPS of APPROACH_STEPS), by angle,
    and over those met off square that fail, the median reach and heading sweep of their last steps (tail_motion).
    A point whose start is not free (khepmj.world.world.START_CLEARANCE_MM from every face) is left out."""
    from khepmj.sim.simulator import BatchSimulator, Jobs

    world = next(iter(worlds.values()))  # one arena: the robots differ, the faces do not
    angles = np.radians(APPROACH_DEG)
    starts, kept = [], []  # starts: (x, y, heading, angle index), `trials` of each
    for x, y, heading in points:
        _, away = face_normal(world, x, y)
        sx, sy = x + APPROACH_MM * np.cos(away), y + APPROACH_MM * np.sin(away)
        if world.is_free(np.array([sx]), np.array([sy]))[0]:
            kept.append([x, y, heading])
            starts += [(sx, sy, heading + a, i) for i, a in enumerate(angles) for _ in range(trials)]
    result = {"points": kept, "approach_mm": APPROACH_MM, "steps": APPROACH_STEPS,
              "stuck_steps": APPROACH_STUCK_STEPS, "trials": trials, "angles_deg": list(APPROACH_DEG),
              "stuck_share": {}}
    if not starts:
        return result
    x, y, h, which = (np.array(c) for c in zip(*starts))
    seeds = np.tile(np.arange(1, trials + 1), len(starts) // trials)
    for m, w in worlds.items():
        stalled = np.zeros((len(cells), len(angles)))
        tails = []  # (mm, rad) of each episode met off square that did not reach the lamp
        with BatchSimulator(w, noise=True, max_steps=APPROACH_STEPS) as sim:
            for c, (_, genome) in enumerate(cells):
                out = sim.evaluate(genome[None], Jobs.make(0, x, y, h, seeds), trajectory=True)
                for j, path in enumerate(out.trajectories):
                    stalled[c, which[j]] += not out.reached[j] and ends_stuck(path, APPROACH_STUCK_STEPS)
                    if not out.reached[j] and APPROACH_DEG[which[j]] != 0:
                        tails.append(tail_motion(path, APPROACH_STUCK_STEPS))
        stalled /= len(kept) * trials
        mm, rad = np.median(tails, axis=0) if tails else (0.0, 0.0)
        share = result["stuck_share"][m] = {"by_angle": [round(float(v), 4) for v in stalled.mean(axis=0)],
                                            "all": round(float(stalled.mean()), 4),
                                            "off_square_failed_tail_mm": round(float(mm), 2),
                                            "off_square_failed_tail_deg": round(float(np.degrees(rad)), 2)}
        print(f"into {len(kept)} stall point{'s' * (len(kept) != 1)} from {list(APPROACH_DEG)} deg off square, "
              f"{m} ends stuck in {share['all']:.3f}: by angle {share['by_angle']}; met off square and failed, "
              f"its last {APPROACH_STUCK_STEPS} steps span a median {mm:.1f} mm and {np.degrees(rad):.1f} deg",
              flush=True)
    return result


def stuck_rows(cells, worlds, trials: int) -> dict:
    """The stuck measurement (noise on, `trials` from each start point) of each (name, genome) on each model."""
    from khepmj.sim.protocol import test_jobs
    from khepmj.sim.simulator import BatchSimulator

    rows, total = [], {m: {"episodes": 0, "reached": 0, "stuck": 0, "other_failures": 0} for m in MODELS}
    for name, genome in cells:
        row = {"cell": name}
        for m, world in worlds.items():
            with BatchSimulator(world, noise=True) as sim:
                out = sim.evaluate(genome[None], test_jobs(world, trials, 0, goal_radius_mm=sim.goal_radius_mm),
                                   trajectory=True)
            row[m] = stuck(world, out)
            for k in total[m]:
                total[m][k] += row[m][k]
        rows.append(row)
        print(f"{row['cell']}, with noise: " + "  ".join(
            f"{m} reached {row[m]['reached'] / row[m]['episodes']:.2f}, stuck "
            f"{row[m]['stuck'] / row[m]['episodes']:.2f}" for m in MODELS), flush=True)
    poses = {m: [p for r in rows for p in r[m]["stuck_poses"]] for m in MODELS}
    for m in MODELS:
        t = total[m]
        square = np.mean([min(p[1], 180 - p[1]) < 1 for p in poses[m]]) if poses[m] else 0.0
        where = (f"; at {min(p[0] for p in poses[m])}-{max(p[0] for p in poses[m])} mm from a face, "
                 f"{square:.2f} of them within 1 deg of square to it") if poses[m] else ""
        print(f"{m}, with noise, of {t['episodes']} episodes: reached {t['reached'] / t['episodes']:.3f}, stuck "
              f"{t['stuck'] / t['episodes']:.3f}, other failures {t['other_failures'] / t['episodes']:.3f}{where}")
    return {"noise": True, "trials": trials, "stuck_steps": STUCK_STEPS, "stuck_mm": STUCK_MM,
            "stuck_rad": STUCK_RAD, "cells": rows, "total": total}


if __name__ == "__main__":
    run(main)
