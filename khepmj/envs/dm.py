"""A dm_env environment: one Khepera in an arena, stepped by the evaluator's own machinery.

Each step is one control step of `LockstepBatch` with a single job, so an episode is
bit for bit the job `env.job` in `BatchSimulator.evaluate`: the observation carries the
exact (noisy) readings the evaluator's MLP would see at that step, and the episode
ends where the evaluator would stop (at the goal, or after max_steps steps).

Observation: a dict of `ir` (8,) counts, `light` (8,) readings, `pose` (3,) x mm,
y mm, heading rad. Action: one of the paper's four (khepmj.world.motion: 0 forward, 1 back,
2 turn right, 3 turn left), or with action="outputs" the MLP's two outputs in [0, 1]
mapped through controller.actions. Reward: "fitness" gives the paper's fitness
(eqs. 1 and 2) once, at the last step, and 0 before; "shaped" gives A * (decrease in
distance to the goal, mm) every step (A = 0.1, so mm / 10) plus, at the last step,
the rest of the fitness, so that an episode's return is its fitness minus
A * (B - start distance), a constant of the start. Discount 1.0; reaching the goal is
a termination (discount 0), running out of steps a truncation (discount 1).

The goal lamp (issue 16): lamp=None is the arena's `lamp` site; (x mm, y mm) puts it there for
every episode; "random" draws it each episode over free space (before the start, which is then
drawn at least the goal radius + 50 mm from it). The episode is then the job with that lamp, and
render() draws the lamp where the episode has it.
"""

import os

import dm_env
import mujoco
import numpy as np
from dm_env import specs

from khepmj.errors import KhepmjError
from khepmj.evolution.patterns import GOAL_MARGIN_MM
from khepmj.fitness import B_MM, MAX_STEPS, A, fitness
from khepmj.sim import controller
from khepmj.sim.simulator import GOAL_RADIUS_MM, BatchSimulator, Jobs, LockstepBatch
from khepmj.viz import gl
from khepmj.world import sensors
from khepmj.world.world import N_SENSORS, World

ACTIONS = ("discrete", "outputs")
REWARDS = ("fitness", "shaped")
NOISE_SEED_LIMIT = 2**63  # noise seeds drawn in [0, 2**63), as noise.derive_seed gives
TOP_VIEW_MARGIN = 1.05  # the top-down camera shows a little floor beyond the walls

Random = int | np.random.RandomState | np.random.Generator | None


class KheperaEnv(dm_env.Environment):
    """One Khepera in `arena` (a path, a name in arena/, or a World), as a dm_env.Environment.

    model: the robot model when arena is not a World ('wheeled', 'upright' or 'planar', as world.model).

    start: (x mm, y mm, heading rad) for every episode, or None to draw each start
    uniformly from free space (heading uniform) with `random`. random: an int seed, a
    np.random.RandomState or Generator (dm_control style); each episode's noise seed
    is drawn from it too, unless `noise_seed` fixes it. The same seed gives the same
    episodes.
    """

    def __init__(self, arena: str | os.PathLike | World | None = None, *,
                 start: tuple[float, float, float] | None = None, random: Random = None,
                 action: str = "discrete", reward: str = "fitness", max_steps: int = MAX_STEPS,
                 goal_radius_mm: float = GOAL_RADIUS_MM, noise: bool = True, occlusion: bool = False,
                 noise_seed: int | None = None, model: str = "wheeled",
                 lamp: tuple[float, float] | str | None = None):
        if action not in ACTIONS:
            raise KhepmjError(f"action={action!r} is not one of {', '.join(ACTIONS)}")
        if reward not in REWARDS:
            raise KhepmjError(f"reward={reward!r} is not one of {', '.join(REWARDS)}")
        if int(max_steps) < 1:
            raise KhepmjError(f"max_steps={max_steps} must be at least 1")
        world = arena if isinstance(arena, World) else World(arena, model=model)
        # one robot: a thread pool would only add overhead to every step
        self._sim = BatchSimulator(world, threads=1, max_steps=int(max_steps),
                                   goal_radius_mm=goal_radius_mm, noise=noise, occlusion=occlusion,
                                   native=False)  # the env steps LockstepBatch itself
        self._action_kind, self._reward_kind = action, reward
        self._random = _as_random(random)
        self._lamp_kind = self._check_lamp(lamp)
        self._goal = None if isinstance(self._lamp_kind, str) else self._lamp_kind
        self._fixed_start = None if start is None else self._check_start(start)
        self._fixed_noise_seed = None if noise_seed is None else _check_noise_seed(noise_seed)
        self._observation_spec = observation_specs(world, noise)
        self._action_spec = (specs.DiscreteArray(4, dtype=np.int64, name="action") if action == "discrete"
                             else specs.BoundedArray((2,), np.float64, 0.0, 1.0, name="outputs"))
        self._batch: LockstepBatch | None = None
        self._start: tuple[float, float, float] | None = None
        self._noise_seed: int | None = None
        self._steps = 0
        self._distance = float("nan")
        self._reset_next = True
        self._renderer = None
        self._render_data = mujoco.MjData(world.render_model)
        self._scene_option = mujoco.MjvOption()
        # the eight IR rays would hide the robot in a view of the whole arena
        self._scene_option.flags[mujoco.mjtVisFlag.mjVIS_RANGEFINDER] = False

    # --- dm_env.Environment -----------------------------------------------------
    def reset(self) -> dm_env.TimeStep:
        if self._lamp_kind == "random":
            self._goal = self._draw_lamp()
        self._start = self._fixed_start or self._draw_start()
        self._noise_seed = (self._fixed_noise_seed if self._fixed_noise_seed is not None
                            else _draw_noise_seed(self._random))
        # the MLP weights are unused (the caller chooses the actions) but the batch carries them
        w_in = np.zeros((1, controller.N_INPUTS, controller.N_HIDDEN))
        w_out = np.zeros((1, controller.N_HIDDEN, controller.N_OUTPUTS))
        self._batch = LockstepBatch(self._sim, w_in, w_out, self.job)
        self._steps = 0
        self._distance = float(self._batch.distance()[0])
        self._reset_next = False
        return dm_env.restart(self._observe())

    def step(self, action) -> dm_env.TimeStep:
        if self._reset_next:
            return self.reset()
        speeds = controller.wheel_speeds(np.array([self._paper_action(action)]), self._motor_u)
        self._batch.apply(speeds)
        self._steps += 1
        if self._batch.unstable[0]:
            self._reset_next = True
            raise KhepmjError(f"the physics blew up at step {self._steps} of this episode (MuJoCo reset the "
                              "simulation): its outcome is not a fitness; reset() starts another")
        previous, self._distance = self._distance, float(self._batch.distance()[0])
        reached = self._distance < self._sim.goal_radius_mm
        last = reached or self._steps >= self._sim.max_steps
        reward = self._reward(previous, reached, last)
        observation = self._observe()
        self._reset_next = last
        if reached:
            return dm_env.termination(reward, observation)
        if last:
            return dm_env.truncation(reward, observation)
        return dm_env.transition(reward, observation)

    def observation_spec(self) -> dict[str, specs.BoundedArray]:
        return self._observation_spec

    def action_spec(self) -> specs.BoundedArray:
        return self._action_spec

    def close(self) -> None:
        self._sim.close()
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    # --- the current episode ----------------------------------------------------
    @property
    def world(self) -> World:
        return self._sim.world

    @property
    def max_steps(self) -> int:
        return self._sim.max_steps

    @property
    def goal_radius_mm(self) -> float:
        return self._sim.goal_radius_mm

    @property
    def physics_state(self) -> np.ndarray:
        """The robot's full-physics state now (world.state_spec), as render() and khepmj.viz.viewer draw it."""
        if self._batch is None:
            raise KhepmjError("nothing to draw yet: call reset() first")
        return self._batch.state[0]

    @property
    def start(self) -> tuple[float, float, float] | None:
        """(x mm, y mm, heading rad) of the current episode; None before the first reset."""
        return self._start

    @property
    def noise_seed(self) -> int | None:
        """The noise seed of the current episode; None before the first reset."""
        return self._noise_seed

    @property
    def random(self) -> np.random.RandomState | np.random.Generator:
        """Where the next episodes' starts and noise seeds are drawn from (settable, as `random=`)."""
        return self._random

    @random.setter
    def random(self, random: Random) -> None:
        self._random = _as_random(random)

    @property
    def unstable(self) -> bool:
        """Whether the physics blew up in the last step (step() raised; reset() starts another)."""
        return self._batch is not None and bool(self._batch.unstable[0])

    @property
    def steps(self) -> int:
        """Control steps taken in the current episode."""
        return self._steps

    @property
    def distance_mm(self) -> float:
        """Distance from the robot's centre to the goal now (mm), as the evaluator measures it."""
        return self._distance

    @property
    def job(self) -> Jobs:
        """The current episode as a job for BatchSimulator.evaluate (genome index 0)."""
        if self._start is None:
            raise KhepmjError("the environment has no episode yet: call reset() first")
        if self._goal is None:
            return Jobs.make(0, *self._start, self._noise_seed)
        return Jobs.make(0, *self._start, self._noise_seed, *self._goal)

    @property
    def goal_mm(self) -> np.ndarray:
        """Where the goal lamp is in the current episode (x mm, y mm)."""
        return self.world.goal_mm if self._goal is None else np.array(self._goal)

    # --- internals --------------------------------------------------------------
    def _observe(self) -> dict[str, np.ndarray]:
        ir, light, self._motor_u = self._batch.readings(self._steps)
        b = self._batch
        pose = np.array([b.x[0], b.y[0], b.heading[0]])
        return {"ir": ir[0].copy(), "light": light[0].copy(), "pose": pose}

    def _paper_action(self, action) -> int:
        if self._action_kind == "outputs":
            out = np.asarray(action, dtype=float)
            if out.shape != (2,) or not np.isfinite(out).all():
                raise KhepmjError(f"action {action!r} must be the two outputs, finite numbers in [0, 1]")
            return int(controller.actions(out[None])[0])
        a = np.asarray(action)
        if a.shape != () or not np.issubdtype(a.dtype, np.integer) or not 0 <= int(a) < 4:
            raise KhepmjError(f"action {action!r} must be 0 forward, 1 back, 2 turn right or 3 turn left")
        return int(a)

    def _reward(self, previous: float, reached: bool, last: bool) -> float:
        score = float(fitness(self._distance, self._steps, reached, self._sim.max_steps)) if last else 0.0
        if self._reward_kind == "fitness":
            return score
        shaped = A * (previous - self._distance)
        if last:  # the reach bonus, and the distance that reaching counts as 0
            shaped += score - A * (B_MM - self._distance)
        return shaped

    def _check_start(self, start) -> tuple[float, float, float]:
        try:
            x, y, heading = (float(v) for v in start)
        except (TypeError, ValueError):
            raise KhepmjError(f"start={start!r} must be (x mm, y mm, heading rad)") from None
        if not np.isfinite(heading):
            raise KhepmjError(f"start heading {heading} is not a finite angle (radians)")
        self.world.check_start(x, y)
        if self._lamp_kind == "random":
            return (x, y, heading)  # each episode's lamp is drawn away from it
        goal = self.goal_mm
        if np.hypot(x - goal[0], y - goal[1]) < self._sim.goal_radius_mm:
            raise KhepmjError(f"start point ({x:g}, {y:g}) mm is within {self._sim.goal_radius_mm:g} mm "
                              "of the lamp: the episode would be over before its first step")
        return (x, y, heading)

    def _draw_start(self) -> tuple[float, float, float]:
        # a drawn lamp keeps the test's margin (khepmj.sim.protocol.GOAL_MARGIN_MM) from the start
        reach = self._sim.goal_radius_mm + (GOAL_MARGIN_MM if self._lamp_kind == "random" else 0.0)
        return draw_start(self.world, self._random, reach, self.goal_mm)

    def _draw_lamp(self) -> tuple[float, float]:
        """A lamp over free space (a fixed start keeps the margin from it)."""
        while True:
            x, y = self.world.sample_free(self._random, 1)[0]
            s = self._fixed_start
            if s is None or np.hypot(x - s[0], y - s[1]) >= self._sim.goal_radius_mm + GOAL_MARGIN_MM:
                return (float(x), float(y))

    def _check_lamp(self, lamp):
        if lamp is None or (isinstance(lamp, str) and lamp == "random"):
            return lamp
        try:
            if isinstance(lamp, str):
                raise ValueError
            x, y = (float(v) for v in lamp)
        except (TypeError, ValueError):
            raise KhepmjError(f"lamp={lamp!r} must be None, 'random' or (x mm, y mm)") from None
        self.world.check_goal((x, y), "lamp", self._sim.goal_radius_mm)
        return (x, y)

    # --- rendering --------------------------------------------------------------
    def render(self, height: int = 240, width: int = 320, camera: int | str | None = None) -> np.ndarray:
        """The current state as an (height, width, 3) uint8 RGB image, rendered off-screen.

        camera: None for a top-down view of the whole arena (+x right, +y up), or a
        camera of the model by name or id. The off-screen OpenGL back end is chosen on the
        first call, as the scripts choose it (khepmj.viz.gl: EGL, else OSMesa, or MUJOCO_GL
        when set); no display is needed.
        """
        if self._batch is None:
            raise KhepmjError("nothing to render yet: call reset() first")
        model, data = self.world.render_model, self._render_data
        mujoco.mj_setState(model, data, self._batch.state[0], self.world.state_spec)
        mujoco.mj_forward(model, data)
        if self._goal is not None:
            self.world.place_lamp(model, data, self._goal)
        renderer = self._renderer_for(int(height), int(width))
        view = _top_camera(self.world, width / height) if camera is None else camera
        try:
            renderer.update_scene(data, camera=view, scene_option=self._scene_option)
        except ValueError as exc:
            raise KhepmjError(f"camera {camera!r}: {exc} (None gives the top-down view)") from None
        return renderer.render()

    def _renderer_for(self, height: int, width: int):
        r = self._renderer
        if r is not None and (r.height, r.width) == (height, width):
            return r
        if r is not None:
            r.close()
        if height < 1 or width < 1:
            raise KhepmjError(f"image size {height} x {width} must be at least 1 x 1 pixels")
        # before the first GL context: mujoco chose GLFW on import when MUJOCO_GL was unset, and GLFW
        # needs a display (gl.choose switches mujoco's GL context to the back end that renders)
        gl.choose()
        vis = self.world.render_model.vis.global_
        # only rendering reads the offscreen buffer size, so growing it leaves physics alone
        vis.offwidth, vis.offheight = max(vis.offwidth, width), max(vis.offheight, height)
        try:
            self._renderer = mujoco.Renderer(self.world.render_model, height, width)
        except Exception as exc:  # each OpenGL backend fails its own way
            self._renderer = None
            backend = os.environ.get("MUJOCO_GL", "")
            raise KhepmjError(
                f"cannot render off-screen (MUJOCO_GL={backend!r}): {_first_line(exc)}; headless, install "
                "libegl1 and set MUJOCO_GL=egl, or install libosmesa6 and set MUJOCO_GL=osmesa"
            ) from None
        return self._renderer


def _as_random(random: Random) -> np.random.RandomState | np.random.Generator:
    if isinstance(random, np.random.RandomState | np.random.Generator):
        return random
    if random is None or (isinstance(random, int | np.integer) and not isinstance(random, bool)):
        return np.random.RandomState(random)
    raise KhepmjError(f"random={random!r} must be an int seed, a np.random.RandomState or Generator, or None")


def draw_start(world: World, rng: np.random.RandomState | np.random.Generator, reach_mm: float,
               goal_mm=None) -> tuple[float, float, float]:
    """A start (x mm, y mm, heading rad) uniform over free space, reach_mm or more from the goal
    (the arena's lamp unless goal_mm is given)."""
    goal = world.goal_mm if goal_mm is None else goal_mm
    while True:
        x, y = world.sample_free(rng, 1)[0]
        heading = float(rng.uniform(-np.pi, np.pi))
        if np.hypot(x - goal[0], y - goal[1]) >= reach_mm:
            return (float(x), float(y), heading)


def _draw_noise_seed(rng: np.random.RandomState | np.random.Generator) -> int:
    draw = rng.integers if isinstance(rng, np.random.Generator) else rng.randint
    return int(draw(0, NOISE_SEED_LIMIT, dtype=np.uint64))


def _check_noise_seed(seed) -> int:
    if not isinstance(seed, int | np.integer) or not 0 <= int(seed) < 2**64:
        raise KhepmjError(f"noise_seed={seed!r} must be an integer in 0..2**64 - 1")
    return int(seed)


def _arena_extent_mm(world: World) -> tuple[np.ndarray, np.ndarray]:
    """Lower-left and upper-right corners (mm) of a box holding every wall and obstacle."""
    fp = world.footprints
    c, s = np.abs(np.cos(fp.box_yaw)), np.abs(np.sin(fp.box_yaw))
    hx, hy = fp.box_half[:, 0], fp.box_half[:, 1]
    box_half = np.stack([c * hx + s * hy, s * hx + c * hy], -1)  # of each rotated box's bounding box
    lo = np.concatenate([fp.box_centre - box_half, fp.disc_centre - fp.disc_radius[:, None]])
    hi = np.concatenate([fp.box_centre + box_half, fp.disc_centre + fp.disc_radius[:, None]])
    return lo.min(axis=0), hi.max(axis=0)


def observation_specs(world: World, noise: bool) -> dict[str, specs.BoundedArray]:
    lo, hi = _arena_extent_mm(world)
    # the light noise multiplies by 0.95..1.05, so readings reach 47.5..525
    light_lo, light_hi = (sensors.LIGHT_MIN, sensors.LIGHT_DARK)
    if noise:
        light_lo, light_hi = light_lo * 0.95, light_hi * 1.05
    return {
        "ir": specs.BoundedArray((N_SENSORS,), np.float64, 0.0, sensors.IR_MAX, name="ir"),
        "light": specs.BoundedArray((N_SENSORS,), np.float64, light_lo, light_hi, name="light"),
        "pose": specs.BoundedArray((3,), np.float64, [lo[0], lo[1], -np.pi], [hi[0], hi[1], np.pi],
                                   name="pose"),
    }


def _top_camera(world: World, aspect: float) -> mujoco.MjvCamera:
    """A free camera straight above the arena's centre, far enough to see all of it."""
    lo, hi = _arena_extent_mm(world)
    half = (hi - lo) / 2000.0
    tan = np.tan(np.deg2rad(world.model.vis.global_.fovy) / 2)
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    cam.lookat[:] = ((lo[0] + hi[0]) / 2000.0, (lo[1] + hi[1]) / 2000.0, 0.0)
    cam.distance = max(half[1], half[0] / aspect) / tan * TOP_VIEW_MARGIN
    cam.elevation, cam.azimuth = -90.0, 90.0  # looking down, +y up the image
    return cam


def _first_line(exc: Exception) -> str:
    text = str(exc).strip().splitlines()
    return text[0] if text else type(exc).__name__
