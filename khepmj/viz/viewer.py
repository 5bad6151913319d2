"""The live viewer: MuJoCo's interactive window with a controller driving in real time.

An episode is one job (start, heading, noise seed) stepped control step by control step by the
evaluator's own LockstepBatch, so it ends exactly where BatchSimulator.evaluate ends the same job;
a test start runs trial 0 of `evaluate --seed S` from that point. The window (`Window`) is
mujoco.viewer's passive viewer on the world's render model: each frame poses the robot from the
batch's physics state and draws the lamp, the goal circle and the path so far as user_scn lines,
with an overlay of the readings the controller saw, its action, the step and the distance to the
lamp. The window only shows: dragging the robot with the mouse changes nothing in the episode.
100 control steps a second is real time (motion.CONTROL_PERIOD_S); between frames the episode
takes as many steps as the clock and the speed ask for. Keys (KEYS) reach `Viewer.press` from
the viewer's thread through a queue. khepmj.envs.gym's render_mode="human" draws in a Window too.
"""

import os
import queue
import re
import sys
import threading
import time
import warnings

import mujoco
import numpy as np

from khepmj.errors import KhepmjError
from khepmj.fitness import fitness
from khepmj.sim import controller
from khepmj.sim.protocol import GOAL_MARGIN_MM, test_jobs
from khepmj.sim.simulator import BatchSimulator, Jobs, LockstepBatch
from khepmj.sim.tree import SENSOR_PLACES, TreeController
from khepmj.viz.pictures import plan_bounds_mm
from khepmj.world import motion
from khepmj.world.noise import derive_seed
from khepmj.world.world import World

NO_DISPLAY_HINT = ("run it under a virtual display (xvfb-run -a khepmj view ...) or make a video instead "
                   "(khepmj render RUN --out best.mp4)")
FRAME_HZ = 30  # window updates a second; the control steps keep to the clock between them
SPEEDS = (0.1, 0.25, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0)  # real-time factors the +/- keys step through
MAX_LAG_S = 0.25  # a machine too slow for the speed falls behind by this much at most, then slows
TRAIL_STEP_M = 0.002  # the trail: one line geom per 2 mm moved
TRAIL_RGBA = np.array([0.15, 0.35, 0.95, 1.0], np.float32)  # blue, as in the videos
GOAL_RGBA = np.array([0.95, 0.75, 0.1, 1.0], np.float32)
LINE_PX = 4.0
RING_SEGMENTS = 64
CLOSE_TIMEOUT_S = 5.0
LIFT_M = 0.002  # lines just above the floor, so that it never hides them
_RANDOM_ROLE, _START_ROLE = 7_301, 7_302  # noise seeds of random and --start episodes
_CLOSE = object()  # tells the texts thread to stop

# glfw key codes (mujoco.viewer passes them to key_callback) and what they do; MuJoCo's own
# shortcuts use every letter, and in passive mode these keys do nothing of MuJoCo's
KEY_RIGHT, KEY_LEFT, KEY_ENTER, KEY_KP_ENTER, KEY_SPACE, KEY_BACKSPACE = 262, 263, 257, 335, 32, 259
KEY_EQUAL, KEY_KP_ADD, KEY_MINUS, KEY_KP_SUBTRACT = 61, 334, 45, 333
KEYS = (("Right / Left", "next / previous test start"), ("Enter", "a random start"), ("Space", "pause"),
        ("Backspace", "restart"), ("+ / -", "faster / slower"))


def display_problem() -> str | None:
    """Why no window opens here (no display, GLFW cannot start or cannot make an OpenGL window), or None."""
    if sys.platform.startswith("linux") and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        return "no display (DISPLAY is not set)"
    try:
        import glfw
    except ImportError as exc:  # pyglfw raises it when the GLFW library is missing
        return f"GLFW cannot load ({exc})"
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")  # GLFW reports its errors as warnings: keep them for the message
        if not glfw.init():
            return f"GLFW cannot start ({_last_warning(caught, 'glfw.init failed')})"
        # a hidden window: the viewer's thread would wait forever for one it cannot make
        glfw.window_hint(glfw.VISIBLE, glfw.FALSE)
        probe = glfw.create_window(16, 16, "khepmj", None, None)
        glfw.default_window_hints()
        if not probe:
            return f"GLFW cannot open an OpenGL window ({_last_warning(caught, 'no window')})"
        glfw.destroy_window(probe)
    return None


def require_display() -> None:
    """One KhepmjError line saying why no window opens here and what to do instead."""
    why = display_problem()
    if why is not None:
        raise KhepmjError(f"cannot open the viewer's window: {why}; {NO_DISPLAY_HINT}")


class Window:
    """MuJoCo's passive viewer on a world: `show` poses the robot from a physics state and draws the lamp,
    the goal circle, a path and the overlay texts. on_key(code) is called from the viewer's thread."""

    def __init__(self, world: World, goal_radius_mm: float, on_key=None):
        require_display()
        import mujoco.viewer  # imports glfw: only once a window can open

        self.world, self.goal_radius_mm = world, float(goal_radius_mm)
        self.model = world.render_model
        self.data = mujoco.MjData(self.model)
        before = set(threading.enumerate())
        try:
            self.handle = mujoco.viewer.launch_passive(self.model, self.data, key_callback=on_key,
                                                       show_left_ui=False, show_right_ui=False)
        except RuntimeError as exc:  # macOS wants mjpython for a passive viewer
            raise KhepmjError(f"cannot open the viewer's window: {exc}") from None
        # the viewer's own thread: close() waits for it, as exiting under its render loop crashes
        self._threads = [t for t in threading.enumerate() if t not in before]
        with self.handle.lock():
            _aim(self.handle.cam, world)
        # Handle.set_texts waits until the viewer has drawn the texts (a whole frame of a software
        # renderer): a thread of ours waits instead, so that the control steps keep to the clock
        self._texts, self._texts_new = None, threading.Condition()
        self._drawn = None  # what _draw has drawn so far
        self._threads.append(threading.Thread(target=self._post_texts, daemon=True))
        self._threads[-1].start()

    @property
    def running(self) -> bool:
        """False once the user closed the window."""
        return self.handle.is_running()

    def show(self, state: np.ndarray, goal_mm, path_mm: np.ndarray, texts: list) -> None:
        """The robot at this full-physics state, the lamp at goal_mm, the path (n, 2+) mm so far, and
        texts as mujoco.viewer.Handle.set_texts takes them."""
        with self.handle.lock():
            mujoco.mj_setState(self.model, self.data, state, self.world.state_spec)
            mujoco.mj_forward(self.model, self.data)
            self.world.place_lamp(self.model, self.data, goal_mm)
            self._draw(np.asarray(goal_mm, dtype=float) / 1000.0, np.asarray(path_mm, dtype=float)[:, :2] / 1000.0)
        self.handle.sync()
        with self._texts_new:
            self._texts = texts
            self._texts_new.notify()

    def _draw(self, goal_m: np.ndarray, path_m: np.ndarray) -> None:
        """The goal circle and the path as user_scn lines. A line costs ~0.1 ms to make in Python, so
        only the path's new part is added to the lines of the frames before; another path (a new
        episode, a restart) or another lamp starts again."""
        scene, drawn = self.handle.user_scn, self._drawn
        if (drawn is None or len(path_m) < drawn["n"] or not np.array_equal(path_m[0], drawn["first"])
                or not np.array_equal(goal_m, drawn["goal"])):
            scene.ngeom = 0
            _add_ring(scene, goal_m, self.goal_radius_mm / 1000.0)
            drawn = self._drawn = {"n": 1, "first": path_m[0], "last": path_m[0], "goal": goal_m}
        for point in path_m[drawn["n"]:]:
            # a segment per TRAIL_STEP_M moved, so that turning on the spot adds none
            if np.hypot(*(point - drawn["last"])) >= TRAIL_STEP_M and _line(scene, drawn["last"], point, TRAIL_RGBA):
                drawn["last"] = point
        drawn["n"] = len(path_m)

    def _post_texts(self) -> None:
        while True:
            with self._texts_new:
                self._texts_new.wait_for(lambda: self._texts is not None)
                texts, self._texts = self._texts, None  # only the latest: older ones are stale
            if texts is _CLOSE or not self.running:
                return
            self.handle.set_texts(texts)

    def close(self) -> None:
        with self._texts_new:
            self._texts = _CLOSE
            self._texts_new.notify()
        self.handle.close()
        for thread in self._threads:
            thread.join(timeout=CLOSE_TIMEOUT_S)


class Episode:
    """One job of one controller (an MLP genome or a TreeController), stepped as the evaluator steps it."""

    def __init__(self, sim: BatchSimulator, robot, job: Jobs, label: str):
        self.sim, self.job, self.label = sim, job, label
        tree = isinstance(robot, TreeController)
        genomes = robot if tree else controller.check_genomes(robot)
        sim.check_jobs(genomes, job)  # a start in an obstacle or outside the walls: one line
        if tree:
            self.batch = LockstepBatch(sim, None, None, job, tree=robot)
        else:
            w_in, w_out = controller.split(genomes[job.genome])
            self.batch = LockstepBatch(sim, w_in, w_out, job)
        self.steps = 0
        self.path = [self.batch.pose_array()[0]]
        self.ir = self.light = self.action = None  # what the controller read and chose last
        self.over = self._finished()

    def advance(self) -> None:
        """One control step: the evaluator's, readings, controller and physics."""
        ir, light, actions = self.batch.advance(self.steps)
        self.steps += 1
        self.ir, self.light, self.action = ir[0], light[0], int(actions[0])
        self.path.append(self.batch.pose_array()[0])
        self.over = self._finished()

    def _finished(self) -> bool:
        # the evaluator's test, in its order: at the goal, out of steps, or the physics blew up
        return bool(self.batch.finished(self.steps, self.sim.goal_radius_mm, self.sim.max_steps)[0])

    @property
    def pose(self) -> np.ndarray:
        """x mm, y mm, heading rad now."""
        return self.path[-1]

    @property
    def distance_mm(self) -> float:
        return float(self.batch.distance()[0])

    @property
    def unstable(self) -> bool:
        return bool(self.batch.unstable[0])

    @property
    def reached(self) -> bool:
        return self.over and not self.unstable and self.distance_mm < self.sim.goal_radius_mm

    def outcome(self) -> str:
        if self.unstable:
            return f"the physics blew up at step {self.steps} (MuJoCo reset the simulation)"
        score = float(fitness(self.distance_mm, self.steps, self.reached, self.sim.max_steps))
        if self.reached:
            return f"reached the lamp in {self.steps} steps, fitness {score:.1f}"
        return f"{self.steps} steps, {self.distance_mm:.0f} mm from the lamp, fitness {score:.1f}"

    def describe(self) -> str:
        j = self.job
        return (f"{self.label}: ({j.x_mm[0]:.0f}, {j.y_mm[0]:.0f}) mm, heading {j.heading[0]:.3f} rad "
                f"({np.degrees(j.heading[0]):.0f} deg), noise seed {int(j.noise_seed[0])}")


class Viewer:
    """Episodes of one controller in a Window, paced to real time, changed by keys (KEYS).

    The test starts are protocol.test_jobs' trial 0 for `seed`; start: the first episode, a test start's
    index (0 for the first) or (x mm, y mm, heading rad). out: where a line per episode goes."""

    def __init__(self, robot, sim: BatchSimulator, seed: int = 0, start=0, speed: float = 1.0, out=sys.stdout):
        if not (np.isfinite(speed) and 0 < speed <= max(SPEEDS)):
            raise KhepmjError(f"speed {speed:g}: give a real-time factor above 0 and at most {max(SPEEDS):g}")
        self.robot, self.sim, self.world, self.seed, self.out = robot, sim, sim.world, int(seed), out
        self.tests = test_jobs(self.world, 1, self.seed, goal_radius_mm=sim.goal_radius_mm)
        self.rng = np.random.default_rng(derive_seed(self.seed, _RANDOM_ROLE))
        self.speed, self.paused, self.index, self.randoms = float(speed), False, 0, 0
        self.keys: queue.SimpleQueue = queue.SimpleQueue()
        if isinstance(start, int | np.integer):
            self.episode = self._test_episode(int(start))
        else:
            x, y, heading = start
            if np.hypot(x - self.world.goal_mm[0], y - self.world.goal_mm[1]) < sim.goal_radius_mm:
                raise KhepmjError(f"start point ({x:g}, {y:g}) mm is within {sim.goal_radius_mm:g} mm of the lamp: "
                                  "the episode would be over before its first step")
            job = Jobs.make(0, x, y, heading, derive_seed(self.seed, _START_ROLE))
            self.episode = self._begin(job, "start")

    def _begin(self, job: Jobs, label: str) -> Episode:
        episode = Episode(self.sim, self.robot, job, label)
        self._told = [False, False]  # its start, its outcome: said once each, when shown
        return episode

    def _test_episode(self, k: int) -> Episode:
        self.index = k % len(self.tests)
        return self._begin(self.tests.take([self.index]), f"test start {self.index + 1}/{len(self.tests)}")

    def _random_episode(self) -> Episode:
        """A start uniform over free space, as far from the lamp as the test starts are at least."""
        reach = self.sim.goal_radius_mm + GOAL_MARGIN_MM
        goal = self.world.goal_mm
        while True:
            x, y = self.world.sample_free(self.rng, 1)[0]
            if np.hypot(x - goal[0], y - goal[1]) >= reach:
                break
        self.randoms += 1
        heading = float(self.rng.uniform(-np.pi, np.pi))
        job = Jobs.make(0, x, y, heading, derive_seed(self.seed, _RANDOM_ROLE, self.randoms))
        return self._begin(job, f"random start {self.randoms}")

    def press(self, key: int) -> None:
        """What a key does (glfw codes; others are MuJoCo's own or nothing)."""
        on_test = self.episode.label.startswith("test")  # from another start, the arrows go back to the tests
        if key == KEY_RIGHT:
            self.episode = self._test_episode(self.index + 1 if on_test else self.index)
        elif key == KEY_LEFT:
            self.episode = self._test_episode(self.index - 1 if on_test else self.index)
        elif key in (KEY_ENTER, KEY_KP_ENTER):
            self.episode = self._random_episode()
        elif key == KEY_SPACE:
            self.paused = not self.paused
        elif key == KEY_BACKSPACE:
            self.episode = self._begin(self.episode.job, self.episode.label)
        elif key in (KEY_EQUAL, KEY_KP_ADD, KEY_MINUS, KEY_KP_SUBTRACT):
            faster = key in (KEY_EQUAL, KEY_KP_ADD)
            # the next of SPEEDS up or down from the speed now (which --speed may have put between two)
            options = [s for s in SPEEDS if (s > self.speed if faster else s < self.speed)]
            self.speed = (min(options) if faster else max(options)) if options else self.speed

    def step(self) -> None:
        """One control step of the episode."""
        self.episode.advance()

    def _tell(self) -> None:
        """A line when an episode is first shown, and one when it ends."""
        if not self._told[0]:
            print(self.episode.describe(), file=self.out, flush=True)
            self._told[0] = True
        if self.episode.over and not self._told[1]:
            print(f"  {self.episode.outcome()}", file=self.out, flush=True)
            self._told[1] = True

    def run(self, steps: int | None = None) -> Episode:
        """Until the window closes (or, with steps, until the episode has taken that many control
        steps or ended); returns the episode last shown."""
        window = Window(self.world, self.sim.goal_radius_mm, on_key=self.keys.put)
        credit, clock = 0.0, time.perf_counter()
        try:
            while window.running:
                while not self.keys.empty():
                    self.press(self.keys.get())
                now = time.perf_counter()
                if self.paused or self.episode.over:
                    credit = 0.0
                else:
                    due = (now - clock) * self.speed / motion.CONTROL_PERIOD_S
                    credit = min(credit + due, 1.0 + self.speed * MAX_LAG_S / motion.CONTROL_PERIOD_S)
                clock = now
                while credit >= 1.0 and not self.episode.over and (steps is None or self.episode.steps < steps):
                    self.step()
                    credit -= 1.0
                self._tell()
                window.show(self.episode.batch.state[0], self.world.goal_mm, np.array(self.episode.path),
                            self.texts())
                if steps is not None and (self.episode.over or self.episode.steps >= steps):
                    break
                time.sleep(max(0.0, 1.0 / FRAME_HZ - (time.perf_counter() - now)))
        finally:
            window.close()
        return self.episode

    def texts(self) -> list:
        e = self.episode
        state = "paused" if self.paused else ("over" if e.over else "driving")
        head = [("start", e.label), ("", f"({e.job.x_mm[0]:.0f}, {e.job.y_mm[0]:.0f}) mm, "
                                         f"{np.degrees(e.job.heading[0]):.0f} deg"),
                ("speed", f"{self.speed:g}x real time, {state}")]
        status = e.outcome() if e.over else ""
        return overlay(head, e.steps, self.sim.max_steps, e.distance_mm, self.sim.goal_radius_mm,
                       e.ir, e.light, e.action, status, keys=True)


def overlay(head: list, step: int, max_steps: int, distance_mm: float, goal_radius_mm: float,
            ir, light, action, status: str = "", keys: bool = False) -> list:
    """The window's texts (for Handle.set_texts): top left what is shown, the step, the distance to
    the lamp and the action; top right the 8 IR and 8 light readings the controller read last;
    bottom left the outcome once the episode is over, bottom right the keys (Viewer's)."""
    rows = head + [("step", f"{step} / {max_steps}"),
                   ("lamp", f"{distance_mm:.0f} mm away (the goal: under {goal_radius_mm:g} mm)"),
                   ("action", "-" if action is None else motion.ACTION_NAMES[int(action)])]
    labels = ["sensor"] + [f"{i} {place}" for i, place in enumerate(SENSOR_PLACES)]
    if ir is None:
        values = ["IR    light"] + ["-"] * len(SENSOR_PLACES)
    else:
        values = ["IR    light"] + [f"{v:4.0f}   {w:4.0f}" for v, w in zip(ir, light)]
    grid = mujoco.mjtGridPos
    texts = [(None, grid.mjGRID_TOPLEFT, "\n".join(r[0] for r in rows), "\n".join(r[1] for r in rows)),
             (None, grid.mjGRID_TOPRIGHT, "\n".join(labels), "\n".join(values))]
    if keys:
        texts.append((None, grid.mjGRID_BOTTOMRIGHT, "\n".join(k for k, _ in KEYS), "\n".join(w for _, w in KEYS)))
    if status:
        texts.append((None, grid.mjGRID_BOTTOMLEFT, "outcome", status))
    return texts


def _aim(cam: mujoco.MjvCamera, world: World) -> None:
    """A free camera over the arena's centre, tilted a little, far enough to see all of it."""
    lo, hi = (corner / 1000.0 for corner in plan_bounds_mm(world))
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    cam.lookat[:] = (*((lo + hi) / 2), 0.0)
    cam.elevation, cam.azimuth = -70.0, 90.0  # +x to the right, +y away from the viewer
    cam.distance = 1.6 * float(np.max(hi - lo))


def _line(scene: mujoco.MjvScene, a: np.ndarray, b: np.ndarray, rgba: np.ndarray) -> bool:
    if scene.ngeom >= scene.maxgeom:
        return False
    geom = scene.geoms[scene.ngeom]
    mujoco.mjv_initGeom(geom, mujoco.mjtGeom.mjGEOM_LINE, np.zeros(3), np.zeros(3), np.eye(3).ravel(), rgba)
    mujoco.mjv_connector(geom, mujoco.mjtGeom.mjGEOM_LINE, LINE_PX, np.append(a, LIFT_M), np.append(b, LIFT_M))
    scene.ngeom += 1
    return True


def _add_ring(scene: mujoco.MjvScene, centre_m: np.ndarray, radius_m: float) -> None:
    """The goal circle: the episode ends once the robot's centre is inside it."""
    angles = np.linspace(0.0, 2 * np.pi, RING_SEGMENTS + 1)
    points = centre_m + radius_m * np.column_stack([np.cos(angles), np.sin(angles)])
    for a, b in zip(points[:-1], points[1:]):
        _line(scene, a, b, GOAL_RGBA)



def _last_warning(caught, default: str) -> str:
    """GLFW's last error as it wrote it: "(65550) b'X11: Failed to open display :9'" -> "X11: Failed ..."."""
    if not caught:
        return default
    text = str(caught[-1].message).strip()
    quoted = re.search(r"b'(.*)'$", text)
    return quoted.group(1) if quoted else text
