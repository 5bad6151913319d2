"""The world: the Khepera attached to an arena, compiled, with its lamps and free space.

Robot and arena are composed in code with dm_control.mjcf (the arena file stays a
plain layout a user can edit). Units here: MuJoCo's metres inside the model,
millimetres at every method of World.
"""

import copy
from pathlib import Path

import mujoco
import numpy as np
from dm_control import mjcf

from khepmj.errors import KhepmjError
from khepmj.fitness import GOAL_RADIUS_MM
from khepmj.resources import ARENA_DIR, DATA, MODELS_DIR
from khepmj.world import geometry, motion

ROOT = DATA  # models/, arena/, configs/: the wheel's copy or the checkout's (khepmj.resources)
ROBOT_XML = MODELS_DIR / "khepera.xml"
# the robot models a run can choose (config key world.model): the wheeled Khepera; the same
# robot held upright (slide x, y, z and a yaw hinge in place of the free joint: it cannot pitch
# or roll, so it cannot tip at a wall, docs/MODEL.md); and a planar base with the same chassis
# and sensors that MuJoCo steps about 2.5x cheaper
ROBOT_MODELS = {name: ROBOT_XML if name in motion.WHEELED_MODELS else MODELS_DIR / "khepera-planar.xml"
                for name in motion.ROBOT_MODEL_NAMES}
# each model's joints that place the robot (the first ones of its frame), and so its pose in qpos
BASE_JOINTS = {"wheeled": (mujoco.mjtJoint.mjJNT_FREE,),  # x y z qw qx qy qz
               "upright": (mujoco.mjtJoint.mjJNT_SLIDE,) * 3 + (mujoco.mjtJoint.mjJNT_HINGE,),  # x y z yaw
               "planar": (mujoco.mjtJoint.mjJNT_SLIDE,) * 2 + (mujoco.mjtJoint.mjJNT_HINGE,)}  # x y yaw
POSE_NQ = {"wheeled": 7, "upright": 4, "planar": 3}
DEFAULT_MODEL = "wheeled"
DEFAULT_ARENA = ARENA_DIR / "paper.xml"

ROBOT_PREFIX = "khepera/"
ROBOT_RADIUS_MM = 27.5
# A start must leave the whole footprint (wheels poke out to 31.5 mm) clear of obstacles.
START_CLEARANCE_MM = 35.0
GRID_MM = 5.0
ARENA_MEMORY = "256K"  # mjData arena: contacts and constraints of one small robot
N_SENSORS = 8
# colours for walls and obstacles an arena gives none of its own (those of arena/paper.xml)
WALL_RGBA = (0.45, 0.32, 0.22, 1.0)
OBSTACLE_RGBA = (0.55, 0.40, 0.28, 1.0)
DEFAULT_GEOM_RGBA = (0.5, 0.5, 0.5, 1.0)  # MuJoCo's, for a geom without rgba or material
# the robot's geoms that only pictures need: the native loop's model goes without them
VISUAL_ONLY = {"wheeled": ("heading_mark", "wheel_left_visual", "wheel_right_visual"),
               "planar": ("chassis_visual", "heading_mark", "caster_front", "caster_back", "wheel_left_visual",
                          "wheel_right_visual")}
# what each model's actuators are, in the order both closed loops write ctrl
MOTORS = {"wheeled": ("motor_left", "motor_right"), "planar": ("left", "right", "lateral")}
# the upright robot is the wheeled one on other joints: the same geoms and motors
VISUAL_ONLY["upright"], MOTORS["upright"] = VISUAL_ONLY["wheeled"], MOTORS["wheeled"]
# Exact speed-ups (the same trajectories bit for bit, tests/test_simulator.py): no BVH midphase
# (a handful of primitive geoms) and no island discovery (one robot is one island).
SPEED_FLAGS = int(mujoco.mjtDisableBit.mjDSBL_MIDPHASE) | int(mujoco.mjtDisableBit.mjDSBL_ISLAND)


def resolve_arena(arena) -> Path:
    """An arena given as a path, or as a name of a file in arena/ ('paper', 'empty.xml')."""
    if arena is None:
        return DEFAULT_ARENA
    path = Path(arena)
    if not path.exists() and not path.is_absolute():
        # ROOT / path: a run's config.yaml stores shipped arenas relative to the data root (arena/paper.xml)
        for candidate in (ARENA_DIR / path, ARENA_DIR / f"{path}.xml", ROOT / path):
            if candidate.exists():
                return candidate
    if not path.exists():
        names = ", ".join(sorted(p.stem for p in ARENA_DIR.glob("*.xml")))
        raise KhepmjError(f"arena file {arena} not found (give a path or one of: {names})")
    return path


def arena_ref(arena) -> str:
    """How a config records an arena: relative to the repository root when it lies inside it
    (a fresh clone elsewhere still finds it), else absolute."""
    path = resolve_arena(arena).resolve()
    try:
        return path.relative_to(ROOT).as_posix()
    except ValueError:
        return str(path)


class World:
    """A compiled robot-in-arena model and the arena's plan-view geometry."""

    def __init__(self, arena=None, model: str = DEFAULT_MODEL):
        if model not in ROBOT_MODELS:
            raise KhepmjError(f"robot model {model!r} is not one of: {', '.join(ROBOT_MODELS)}")
        self.robot_model = model
        self.arena_path = resolve_arena(arena)
        self.mjcf_root = _compose(self.arena_path, model)
        try:
            self.model = mujoco.MjModel.from_xml_string(
                self.mjcf_root.to_xml_string(), self.mjcf_root.get_assets()
            )
        except ValueError as exc:
            raise KhepmjError(f"arena file {self.arena_path}: does not compile: {_first_line(exc)}") from None
        self.model.opt.timestep = motion.TIMESTEP_S
        self.model.opt.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
        # No solver warm start: a step then depends on the state alone, so a rollout cut into
        # any number of calls (one per control step, as the evaluator makes) is bit-identical
        # to one continuous rollout; with it, the cold start of every call would leak in.
        self.model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_WARMSTART) | SPEED_FLAGS
        if model == "planar":  # it has no floor contact: nothing holds it against gravity, nor needs to
            self.model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_GRAVITY)
            # its servos are stable explicitly (kv dt / m below 1), and Euler is 7 % cheaper
            self.model.opt.integrator = mujoco.mjtIntegrator.mjINT_EULER
        self._evaluator_model = None
        self._read_robot()
        self._read_lamps()
        self.footprints = geometry.footprints_of(self.model, self._robot_bodies, self.arena_path)
        self._grid_origin, self._inside = geometry.enclosed_cells(self.footprints, self.arena_path, GRID_MM)
        self._check_free_space()
        self._visual_rgba = self._hide_visual_geoms(self.model)
        self._render_model = None

    # --- robot -------------------------------------------------------------------
    def _read_robot(self):
        m = self.model
        chassis = m.body(ROBOT_PREFIX + "chassis").id
        # the wheeled robots' attachment frame holds their base joints; the planar chassis its own
        frame = int(m.body_parentid[chassis]) if self.robot_model in motion.WHEELED_MODELS else chassis
        kinds = BASE_JOINTS[self.robot_model]
        self._robot_bodies = {b for b in range(m.nbody) if _root_is(m, b, frame)}
        self.chassis_body = chassis
        base = int(m.body_jntadr[frame])
        found = [int(m.jnt_type[base + k]) for k in range(len(kinds))] if base >= 0 else []
        if found != [int(k) for k in kinds] or m.body_weldid[m.body_parentid[frame]] != 0:
            raise KhepmjError(f"arena file {self.arena_path}: the robot must stand free on the floor, "
                              "not inside a body of the arena")
        self.base_qpos = int(m.jnt_qposadr[base])
        self.pose_nq = POSE_NQ[self.robot_model]
        # both closed loops write the controls in this order (world.motor_ctrl)
        motors = [m.actuator(i).name for i in range(m.nu)]
        if motors != [ROBOT_PREFIX + n for n in MOTORS[self.robot_model]]:
            extra = ", ".join(n for n in motors if not n.startswith(ROBOT_PREFIX)) or "?"
            raise KhepmjError(f"arena file {self.arena_path}: has actuators of its own ({extra}); "
                              "an arena holds none, the robot's motors are the only ones")
        self.motor_map = motion.motor_map(self.robot_model)
        self.base_dof = int(m.jnt_dofadr[base])
        self.state_spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
        self.nstate = mujoco.mj_stateSize(m, self.state_spec)
        sites = [m.site(f"{ROBOT_PREFIX}ir{i}") for i in range(N_SENSORS)]
        self.sensor_pos_mm = np.array([s.pos[:2] * 1000.0 for s in sites])
        zaxes = []
        for s in sites:
            mat = np.zeros(9)
            mujoco.mju_quat2Mat(mat, s.quat)
            zaxes.append(mat.reshape(3, 3)[:, 2])
        self.sensor_angle = np.array([np.arctan2(z[1], z[0]) for z in zaxes])
        self.rangefinder_adr = np.array(
            [m.sensor_adr[m.sensor(f"{ROBOT_PREFIX}ir{i}").id] for i in range(N_SENSORS)]
        )
        self.sensor_site = np.array([s.id for s in sites])
        self.rangefinder_cutoff = np.array([m.sensor_cutoff[m.sensor(f"{ROBOT_PREFIX}ir{i}").id]
                                            for i in range(N_SENSORS)])

    # --- how an action moves the robot, and where it is ----------------------------
    def motor_ctrl(self, wheel_speeds: np.ndarray) -> np.ndarray:
        """Actuator controls (B, nu) from wheel speed targets (B, 2) (left, right) in rad/s.

        The wheeled model's actuators are the wheels; the planar model's are its base
        velocities, the differential drive's (khepmj.world.motion.motor_map). The C loop computes
        the same products (closed_loop.c, motor_command).
        """
        if self.robot_model in motion.WHEELED_MODELS:
            return wheel_speeds
        k = self.motor_map
        return wheel_speeds[:, 0:1] * k[None, :, 0] + wheel_speeds[:, 1:2] * k[None, :, 1]

    def poses(self, qpos: np.ndarray, q: int | None = None):
        """x mm, y mm, heading rad (in [-pi, pi)) of qpos rows whose robot pose starts at column q
        (default: the robot's place in the model's qpos)."""
        q = self.base_qpos if q is None else q
        x = qpos[:, q] * 1000.0
        y = qpos[:, q + 1] * 1000.0
        if self.robot_model != "wheeled":  # a yaw hinge: the planar base's third entry, the upright's fourth
            yaw = qpos[:, q + POSE_NQ[self.robot_model] - 1]
            return x, y, (yaw + np.pi) % (2 * np.pi) - np.pi
        w, qx, qy, qz = qpos[:, q + 3], qpos[:, q + 4], qpos[:, q + 5], qpos[:, q + 6]
        return x, y, np.arctan2(2.0 * (w * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz))

    def pose_qpos(self, x_mm: float, y_mm: float, heading: float) -> np.ndarray:
        """The robot's pose as its qpos entries (pose_nq,), at rest on the floor."""
        if self.robot_model == "planar":
            return np.array([x_mm / 1000.0, y_mm / 1000.0, heading])
        if self.robot_model == "upright":
            return np.array([x_mm / 1000.0, y_mm / 1000.0, 0.0, heading])
        return np.array([x_mm / 1000.0, y_mm / 1000.0, 0.0, np.cos(heading / 2), 0.0, 0.0, np.sin(heading / 2)])

    @property
    def evaluator_model(self) -> mujoco.MjModel:
        """The model with MuJoCo's sensors off, for the native loop, which casts the rangefinders'
        rays itself only where they can see something (closed_loop.c, ray_obstacles)."""
        if self._evaluator_model is None:
            self._evaluator_model = self._without_shows() or copy.copy(self.model)
            self._hide_visual_geoms(self._evaluator_model)  # a recompiled model shows them again
            self._evaluator_model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_SENSOR)
        return self._evaluator_model

    def _without_shows(self) -> mujoco.MjModel | None:
        """This model less the robot's massless visual geoms (the heading mark, wheel discs), which
        only pictures need: None if that would change any body's mass or inertia, or a site or body."""
        root = _compose(self.arena_path, self.robot_model, drop=VISUAL_ONLY[self.robot_model])
        m = mujoco.MjModel.from_xml_string(root.to_xml_string(), root.get_assets())
        m.opt.timestep, m.opt.integrator = self.model.opt.timestep, self.model.opt.integrator
        m.opt.disableflags = self.model.opt.disableflags
        same = all(np.array_equal(getattr(m, a), getattr(self.model, a)) for a in
                   ("body_mass", "body_inertia", "body_ipos", "body_iquat", "site_pos", "site_quat", "site_bodyid",
                    "body_parentid", "qpos0", "actuator_trnid", "sensor_adr"))
        return m if same else None

    def ray_obstacles(self):
        """What a rangefinder ray could hit, for the native loop's test of whether to cast it.

        (boxes (n, 6): centre x, y mm, half sizes mm, cos, sin of yaw; discs (m, 3): centre mm,
        radius mm; planes (k, 6): a point mm and the unit normal), or None when some geom
        outside the robot is neither an upright box, cylinder or sphere, a plane, nor static:
        then every ray is cast. Visual geoms count too: rays see them.
        """
        m = self.model
        data = mujoco.MjData(m)
        mujoco.mj_kinematics(m, data)
        boxes, discs, planes = [], [], []
        for g in range(m.ngeom):
            if int(m.geom_bodyid[g]) in self._robot_bodies:
                continue
            if m.body_weldid[m.geom_bodyid[g]] != 0:
                return None  # a moving geom: its footprint is not fixed
            kind, pos = int(m.geom_type[g]), data.geom_xpos[g] * 1000.0
            mat = data.geom_xmat[g].reshape(3, 3)
            if kind == mujoco.mjtGeom.mjGEOM_PLANE:
                planes.append([*pos, *mat[:, 2]])
            elif kind == mujoco.mjtGeom.mjGEOM_SPHERE:
                discs.append([pos[0], pos[1], m.geom_size[g][0] * 1000.0])
            elif kind in (mujoco.mjtGeom.mjGEOM_BOX, mujoco.mjtGeom.mjGEOM_CYLINDER) and abs(mat[2, 2]) >= 0.999:
                if kind == mujoco.mjtGeom.mjGEOM_CYLINDER:
                    discs.append([pos[0], pos[1], m.geom_size[g][0] * 1000.0])
                else:
                    yaw = np.arctan2(mat[1, 0], mat[0, 0])
                    boxes.append([pos[0], pos[1], *(m.geom_size[g][:2] * 1000.0), np.cos(yaw), np.sin(yaw)])
            else:
                return None
        return (np.array(boxes, dtype=float).reshape(-1, 6), np.array(discs, dtype=float).reshape(-1, 3),
                np.array(planes, dtype=float).reshape(-1, 6))

    def _read_lamps(self):
        m = self.model
        names = [m.site(i).name for i in range(m.nsite)]
        lamps = [i for i, n in enumerate(names) if n.startswith("lamp")]
        if "lamp" not in names:
            raise KhepmjError(
                f"arena file {self.arena_path}: no site named 'lamp' (the goal light); "
                "add e.g. <site name=\"lamp\" pos=\"0.85 0.85 0.03\"/> (see arena/README.md)"
            )
        lamps.sort(key=lambda i: names[i] != "lamp")  # the goal first
        self.lamp_names = tuple(names[i] for i in lamps)
        # world positions: a lamp may sit in a body of the arena (site_pos is its offset there)
        data = mujoco.MjData(m)
        mujoco.mj_kinematics(m, data)
        self.lamps_mm = np.array([data.site_xpos[i][:2] * 1000.0 for i in lamps])
        self.goal_mm = self.lamps_mm[0]

    # --- free space --------------------------------------------------------------
    def clearance_mm(self, x_mm, y_mm) -> np.ndarray:
        """Distance from each point to the nearest obstacle or wall (mm), 0 inside one."""
        return self.footprints.distance(np.stack(np.broadcast_arrays(x_mm, y_mm), -1))

    def inside(self, x_mm, y_mm) -> np.ndarray:
        """Whether points lie within the space the walls enclose."""
        x, y = np.broadcast_arrays(np.asarray(x_mm, float), np.asarray(y_mm, float))
        ix = np.floor((x - self._grid_origin[0]) / GRID_MM).astype(int)
        iy = np.floor((y - self._grid_origin[1]) / GRID_MM).astype(int)
        ny, nx = self._inside.shape
        ok = (ix >= 0) & (ix < nx) & (iy >= 0) & (iy < ny)
        out = np.zeros(x.shape, dtype=bool)
        out[ok] = self._inside[iy[ok], ix[ok]]
        return out

    def is_free(self, x_mm, y_mm) -> np.ndarray:
        """Whether the robot can be placed with its centre at these points."""
        return self.inside(x_mm, y_mm) & (self.clearance_mm(x_mm, y_mm) >= START_CLEARANCE_MM)

    def check_start(self, x_mm: float, y_mm: float, what: str = "start point") -> None:
        """Refuse a start point that overlaps an obstacle or a wall, naming it."""
        if not np.isfinite([x_mm, y_mm]).all():
            raise KhepmjError(f"{what} ({x_mm}, {y_mm}) mm is not a finite position")
        if not bool(self.inside(x_mm, y_mm)):
            raise KhepmjError(
                f"{what} ({x_mm:g}, {y_mm:g}) mm lies outside the walls of {self.arena_path.name}"
            )
        gap = float(self.clearance_mm(x_mm, y_mm))
        if gap < START_CLEARANCE_MM:
            near = self.footprints.nearest([x_mm, y_mm])
            raise KhepmjError(
                f"{what} ({x_mm:g}, {y_mm:g}) mm overlaps '{near}' in {self.arena_path.name}: "
                f"the robot's centre needs {START_CLEARANCE_MM:g} mm of clearance (has {gap:.1f})"
            )

    def free_cells(self) -> np.ndarray:
        """Centres (n, 2) in mm of the grid cells where a robot can start."""
        iy, ix = np.nonzero(self._inside)
        pts = self._grid_origin + (np.stack([ix, iy], -1) + 0.5) * GRID_MM
        return pts[self.is_free(pts[:, 0], pts[:, 1])]

    def nearest_free(self, x_mm: float, y_mm: float) -> np.ndarray:
        """The free grid cell centre nearest to a point (ties broken by cell order)."""
        cells = self._free_cells
        d = np.hypot(cells[:, 0] - x_mm, cells[:, 1] - y_mm)
        return cells[int(np.argmin(d))]

    def sample_free(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """n free positions (mm), uniform over free space (rejection sampling)."""
        lo = self._grid_origin
        hi = lo + np.array(self._inside.shape[::-1]) * GRID_MM
        out = np.zeros((0, 2))
        while len(out) < n:
            pts = rng.uniform(lo, hi, size=(max(4 * n, 16), 2))
            out = np.concatenate([out, pts[self.is_free(pts[:, 0], pts[:, 1])]])
        return out[:n]

    def _check_free_space(self):
        self._free_cells = self.free_cells()
        if len(self._free_cells) == 0:
            raise KhepmjError(
                f"arena file {self.arena_path}: no free space for a {2 * ROBOT_RADIUS_MM:g} mm robot "
                "inside the walls"
            )
        self.check_goal(self.goal_mm, "the lamp")

    def check_goal(self, goal_mm, what: str = "the lamp", goal_radius_mm: float | None = None) -> None:
        """Refuse a goal the robot cannot reach: outside the walls, or with no free start within the
        goal radius (inside or too close to an obstacle, or in a closed room the robot does not fit:
        a free cell near the goal is a start that connects to it)."""
        radius = GOAL_RADIUS_MM if goal_radius_mm is None else float(goal_radius_mm)
        x, y = float(goal_mm[0]), float(goal_mm[1])
        where = f"{what} at ({x:g}, {y:g}) mm"
        if not (np.isfinite([x, y]).all() and bool(self.inside(x, y))):
            raise KhepmjError(f"arena file {self.arena_path}: {where} lies outside the walls")
        cells = self._free_cells
        close = np.hypot(cells[:, 0] - x, cells[:, 1] - y) < radius
        if not close.any():
            near = self.footprints.nearest([x, y])
            raise KhepmjError(f"arena file {self.arena_path}: {where} is inside or too close to '{near}': the "
                              f"robot's centre (35 mm clear of obstacles) never comes within {radius:g} mm of it")

    # --- rendering ---------------------------------------------------------------
    @property
    def robot_bodies(self) -> frozenset:
        """The robot's body ids in model and render_model: what moves in a picture."""
        return frozenset(self._robot_bodies)

    def place_lamp(self, model: mujoco.MjModel, data: mujoco.MjData, goal_mm) -> None:
        """Draw the goal lamp at goal_mm (a job's own lamp) in a picture of data, after its kinematics:
        the `lamp` site, and a light named `lamp` when the arena has one. Physics never reads them."""
        site = model.site("lamp").id
        data.site_xpos[site, :2] = np.asarray(goal_mm, dtype=float) / 1000.0
        light = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_LIGHT, "lamp")
        if light >= 0:
            data.light_xpos[light, :2] = np.asarray(goal_mm, dtype=float) / 1000.0


    def _hide_visual_geoms(self, m: mujoco.MjModel) -> dict:
        """Make the arena's purely visual geoms (contype = conaffinity = 0) of m invisible to the IR
        rays (MuJoCo's rays skip a geom whose colour is transparent); render_model shows them."""
        hidden = {}
        for g in range(m.ngeom):
            if int(m.geom_bodyid[g]) in self._robot_bodies or m.geom_contype[g] or m.geom_conaffinity[g]:
                continue
            hidden[g] = (int(m.geom_matid[g]), m.geom_rgba[g].copy())
            m.geom_matid[g] = -1
            m.geom_rgba[g, 3] = 0.0
        return hidden

    @property
    def render_model(self) -> mujoco.MjModel:
        """The model to draw: visual geoms shown, and walls and obstacles that have no colour
        of their own in the colours of the project's arenas (an arena's own colours win)."""
        if self._render_model is None:
            m = copy.deepcopy(self.model)
            for g, (matid, rgba) in self._visual_rgba.items():
                m.geom_matid[g], m.geom_rgba[g] = matid, rgba
            for g in range(m.ngeom):
                plain = m.geom_matid[g] < 0 and np.allclose(m.geom_rgba[g], DEFAULT_GEOM_RGBA)
                arena = int(m.geom_bodyid[g]) not in self._robot_bodies
                if plain and arena and m.geom_type[g] != mujoco.mjtGeom.mjGEOM_PLANE:
                    m.geom_rgba[g] = WALL_RGBA if (m.geom(g).name or "").startswith("wall") else OBSTACLE_RGBA
            self._render_model = m
        return self._render_model

    # --- states ------------------------------------------------------------------
    def initial_states(self, x_mm, y_mm, heading) -> np.ndarray:
        """Full-physics states (B, nstate), the robot at rest on the floor at these poses."""
        data = mujoco.MjData(self.model)
        mujoco.mj_resetData(self.model, data)
        x, y, h = np.broadcast_arrays(*(np.asarray(v, float) for v in (x_mm, y_mm, heading)))
        states = np.empty((x.size, self.nstate))
        q = self.base_qpos
        for i, (xi, yi, hi) in enumerate(zip(x.ravel(), y.ravel(), h.ravel())):
            data.qpos[q:q + self.pose_nq] = self.pose_qpos(xi, yi, hi)
            mujoco.mj_getState(self.model, data, states[i], self.state_spec)
        return states

    @property
    def qpos_offset(self) -> int:
        """Index of qpos[0] in a full-physics state vector (after the time)."""
        return 1

    def __reduce__(self):
        # a world travels (to a worker process) as its arena file and is recompiled there
        return (World, (str(self.arena_path), self.robot_model))


def _compose(arena_path: Path, model: str = DEFAULT_MODEL, drop=()) -> mjcf.RootElement:
    try:
        arena = mjcf.from_path(str(arena_path))
    except Exception as exc:  # lxml and dm_control raise several kinds
        raise KhepmjError(f"arena file {arena_path}: not valid MJCF: {_first_line(exc)}") from None
    robot = mjcf.from_path(str(ROBOT_MODELS[model]))
    for name in drop:  # the robot's geoms named here (the native loop's model goes without them)
        robot.find("geom", name).remove()
    # the floor touches only the wheels and casters (contact bit 2): the chassis never
    # reaches it, and skipping that pair every step is free speed
    for geom in arena.worldbody.find_all("geom"):
        if geom.type == "plane":
            geom.contype, geom.conaffinity = 2, 2
    frame = arena.worldbody.attach(robot)
    if model == "wheeled":  # the planar model carries its own three joints
        frame.add("freejoint", name="base")
    elif model == "upright":  # the floor still carries it (gravity, wheel contacts): only tipping is gone
        for name, kind, axis in (("base_x", "slide", "1 0 0"), ("base_y", "slide", "0 1 0"),
                                 ("base_z", "slide", "0 0 1"), ("base_yaw", "hinge", "0 0 1")):
            frame.add("joint", name=name, type=kind, axis=axis)
    # a small arena: rollout resets each robot's mjData once per control step, and
    # resetting the default 13 MB arena costs more than the physics step itself
    arena.size.memory = ARENA_MEMORY
    return arena


def _first_line(exc: Exception) -> str:
    text = str(exc).strip().splitlines()
    return text[0] if text else type(exc).__name__


def _root_is(m, body: int, root: int) -> bool:
    while body not in (0, root):
        body = int(m.body_parentid[body])
    return body == root
