"""Off-screen videos of a controller: paths recorded by the batched evaluator, posed and drawn.

Nothing here steps physics: `record` asks BatchSimulator for trajectories, and each
frame sets the robot's free joint to a recorded pose (mj_kinematics), renders the
arena from a top-down camera with the path so far as a fading trail (khepmj.viz.trail),
and writes the step count and fitness on the frame. Frames stream into ffmpeg
(imageio-ffmpeg's binary): H.264 yuv420p for .mp4, a per-frame palette for .gif.
write_grid_png runs the 100-start success test and draws it (khepmj.viz.pictures).
A decision tree (khepmj.sim.tree) renders as a genome does, its caption naming the rule in force.
"""

import textwrap
from pathlib import Path

import imageio_ffmpeg
import mujoco
import numpy as np
from PIL import Image, ImageDraw, ImageFont

from khepmj.errors import KhepmjError
from khepmj.fitness import MAX_STEPS, fitness
from khepmj.progress import stage
from khepmj.sim.protocol import lamp_success_rate, success_rate, test_jobs, test_points
from khepmj.sim.simulator import BatchSimulator, Jobs, Outcomes
from khepmj.sim.tree import TreeController
from khepmj.sim.visits import visit
from khepmj.viz import gl
from khepmj.viz.patch import RobotPatch
from khepmj.viz.pictures import grid_figure, plan_bounds_mm, save_png
from khepmj.viz.trail import TRAILS, Overlay, add_box, add_geoms, render_with_depth
from khepmj.world.noise import derive_seed
from khepmj.world.world import World

DEFAULT_SIZE = (480, 480)
DEFAULT_FPS = 30
DEFAULT_EVERY = 4  # one frame per 4 control steps: 2000 steps in 17 s at 30 fps, 20 mm per frame
DEFAULT_STARTS = 4
HOLD_S = 0.5  # the last frame of each start stays this long, with the outcome written on it
MAX_SIZE = 4096
GRID_PATHS = 5  # paths drawn on the grid picture: test points spread over the grid
SUFFIXES = (".mp4", ".gif")

START_RGB = (1.0, 1.0, 1.0)
OUT_OF_SIGHT = (-1e5, -1e5, 0.0)  # a pose that puts the robot outside every picture
WALL_TOP_M = 0.06  # the camera must fit the tops of the walls, nearer to it than the floor
_SEED_ROLE = 7_101


def spread_starts(world: World, n: int) -> np.ndarray:
    """n of the 100 test start points (n, 3), spread over the grid: every (100 // n)-th."""
    points = test_points(world)
    if not 1 <= n <= len(points):
        raise KhepmjError(f"number of start points {n}: give 1 to {len(points)}")
    return points[(np.arange(n) * len(points)) // n]


def frame_steps(steps: int, every: int) -> np.ndarray:
    """The control steps that get a frame: 0, every, 2 every, ... and always the last."""
    picked = np.arange(0, steps + 1, every)
    return picked if picked[-1] == steps else np.append(picked, steps)


def frame_count(steps_per_start, every: int, fps: float, hold_s: float = HOLD_S) -> int:
    """Frames a video of these runs holds (what write_video returns)."""
    hold = int(round(hold_s * fps))
    return sum(len(frame_steps(int(s), every)) + hold for s in steps_per_start)


def record(genome, world: World, starts: np.ndarray, seed: int = 0,
           simulator: BatchSimulator | None = None, max_steps: int = MAX_STEPS, goals=None) -> Outcomes:
    """One run from each start (x mm, y mm, heading rad), with trajectories; goals: (n, 2) mm each
    run's own lamp, or None for the arena's."""
    sim = simulator or BatchSimulator(world, max_steps=max_steps)
    return sim.evaluate(_controllers(genome), _record_jobs(starts, seed, goals), trajectory=True)


def _record_jobs(starts, seed: int, goals=None) -> Jobs:
    starts = np.atleast_2d(np.asarray(starts, dtype=float))
    seeds = np.array([derive_seed(seed, _SEED_ROLE, k) for k in range(len(starts))], dtype=np.uint64)
    own = {} if goals is None else dict(zip(("goal_x_mm", "goal_y_mm"), np.atleast_2d(goals).astype(float).T))
    return Jobs.make(0, starts[:, 0], starts[:, 1], starts[:, 2], seeds, **own)


def _controllers(genome):
    """What BatchSimulator.evaluate takes: a tree as it is, a genome as one row."""
    return genome if isinstance(genome, TreeController) else np.atleast_2d(genome)


def rules_in_force(tree: TreeController, sim: BatchSimulator, starts, seed: int = 0, goals=None) -> list[list[str]]:
    """For each of record()'s runs, the rule of the tree in force at every step (the last one held
    at the final frame): 'rule k/L: <conditions>: <action>'."""
    jobs = _record_jobs(starts, seed, goals)
    run = visit(sim, tree, jobs, readings=False)
    number = {int(k): i + 1 for i, k in enumerate(tree.leaf_ids)}
    texts = {k: f"rule {number[k]}/{len(number)}: {tree.rule(k)}" for k in number}
    out = []
    for j in range(len(jobs)):
        leaves = run.leaf[run.job == j]  # in step order
        out.append([texts[int(k)] for k in leaves] or [""])
    return out


class TopDownView:
    """A top-down picture of the world with the robot posed anywhere (no physics); trail: how the
    path is drawn, "overlay" (painted over the picture) or "geoms" (boxes in the scene; khepmj.viz.trail).
    With the overlay, a frame is a still of the arena rendered once per start and lamp, with the
    robot's few pixels rendered into it (khepmj.viz.patch); patch=False renders the whole scene each
    frame (what the tests compare it with)."""

    def __init__(self, world: World, size: tuple[int, int] = DEFAULT_SIZE, trail: str = "overlay",
                 patch: bool = True):
        gl.choose()
        width, height = _check_size(size)
        if trail not in TRAILS:
            raise KhepmjError(f"trail {trail!r}: give one of {', '.join(TRAILS)}")
        self.world = world
        model = world.render_model
        # visual-only settings: the off-screen buffer must hold the frame
        model.vis.global_.offwidth = max(model.vis.global_.offwidth, width)
        model.vis.global_.offheight = max(model.vis.global_.offheight, height)
        self.renderer = mujoco.Renderer(model, height, width)
        self.data = mujoco.MjData(model)
        self.camera = _top_down_camera(world, width / height)
        self.overlay = Overlay(self) if trail == "overlay" else None
        self.patch = None
        if self.overlay is not None and patch:
            robot = [g for g in range(model.ngeom) if int(model.geom_bodyid[g]) in world.robot_bodies]
            self.patch = RobotPatch(self.renderer, model, self.data, self.camera, robot, world.free_cells(),
                                    self.pose)
        self._still, self._still_of = None, None

    def pose(self, x_mm: float, y_mm: float, heading: float) -> None:
        q = self.world.base_qpos
        self.data.qpos[:] = self.world.render_model.qpos0  # wheels at 0
        self.data.qpos[q:q + self.world.pose_nq] = self.world.pose_qpos(x_mm, y_mm, heading)
        mujoco.mj_kinematics(self.world.render_model, self.data)

    def frame(self, path: np.ndarray, step: int, goal_mm=None) -> np.ndarray:
        """The robot at path[step] with its path so far as a trail: (H, W, 3) uint8; the lamp at
        goal_mm (None: where the arena has it)."""
        def start_mark(scene):  # the start: a white disc under the trail
            add_box(scene, (path[0, 0] / 1000.0, path[0, 1] / 1000.0, 0.0005), (0.012, 0.012, 0.0005), 0.0,
                    START_RGB, mujoco.mjtGeom.mjGEOM_CYLINDER)

        if self.patch is not None:
            still_of = (tuple(path[0, :2]), None if goal_mm is None else tuple(np.asarray(goal_mm, float)))
            if still_of != self._still_of:
                self._still, self._still_of = self._render(OUT_OF_SIGHT, goal_mm, start_mark), still_of
            self._place(path[step], goal_mm)
            return self.overlay.draw(*self.patch.frame(self._still, start_mark), path[:step + 1])
        if self.overlay is not None:
            return self.overlay.draw(*self._render(path[step], goal_mm, start_mark), path[:step + 1])
        self._place(path[step], goal_mm)
        self.renderer.update_scene(self.data, self.camera)
        start_mark(self.renderer.scene)
        add_geoms(self.renderer.scene, path[:step + 1])
        return self.renderer.render().copy()

    def _place(self, pose, goal_mm) -> None:
        self.pose(*pose)
        if goal_mm is not None:
            self.world.place_lamp(self.world.render_model, self.data, goal_mm)

    def _render(self, pose, goal_mm, decorate) -> tuple[np.ndarray, np.ndarray]:
        """The whole scene's (rgb, depth), the robot at pose."""
        self._place(pose, goal_mm)
        self.renderer.update_scene(self.data, self.camera)
        decorate(self.renderer.scene)
        return render_with_depth(self.renderer)

    def close(self) -> None:
        self.renderer.close()
        if self.patch is not None and self.patch.renderer is not None:
            self.patch.renderer.close()


def write_video(genome, world: World, path, starts=None, max_steps: int = MAX_STEPS,
                size: tuple[int, int] = DEFAULT_SIZE, fps: float = DEFAULT_FPS,
                every: int = DEFAULT_EVERY, seed: int = 0, simulator: BatchSimulator | None = None,
                hold_s: float = HOLD_S, goals=None, progress: bool = False, trail: str = "overlay") -> int:
    """A video of one run from each start, one after another; returns the frames written.

    starts: (n, 3) x mm, y mm, heading rad, or a number of spread test points (default 4).
    goals: (n, 2) mm, each run's own lamp (drawn there), or None for the arena's.
    max_steps applies when no simulator is given (a simulator brings its own).
    progress: the frames counted on stderr (khepmj.progress.stage). trail: TopDownView's.
    """
    path = _check_out(path)
    width, height = _check_size(size)
    if path.suffix == ".mp4" and (width % 2 or height % 2):
        raise KhepmjError(f"size {width}x{height}: an H.264 MP4 needs even width and height")
    if every < 1 or fps <= 0:
        raise KhepmjError(f"every {every}, fps {fps}: give every >= 1 and fps > 0")
    if starts is None or np.isscalar(starts):
        starts = spread_starts(world, DEFAULT_STARTS if starts is None else int(starts))
    sim = simulator or BatchSimulator(world, max_steps=max_steps)
    view = TopDownView(world, (width, height), trail)  # before the runs: a missing GL fails fast
    outcomes = record(genome, world, starts, seed, sim, goals=goals)
    rules = rules_in_force(genome, sim, starts, seed, goals) if isinstance(genome, TreeController) else None
    goals = [None] * len(outcomes) if goals is None else np.atleast_2d(goals)
    writer = _open_writer(path, (width, height), fps)
    hold = int(round(hold_s * fps))
    written = 0
    try:
        with stage(f"video {path.name}", frame_count(outcomes.steps, every, fps, hold_s), "frames", progress) as bar:
            for k, trajectory in enumerate(outcomes.trajectories):
                texts = _Captions(world, sim, trajectory, k, len(outcomes), goals[k],
                                  None if rules is None else rules[k], max(24, width // 7))
                for step in frame_steps(len(trajectory) - 1, every):
                    writer.send(_caption(view.frame(trajectory, step, goals[k]), texts.at(step)))
                    bar.update()
                held = _caption(view.frame(trajectory, len(trajectory) - 1, goals[k]), texts.final(outcomes, k))
                for _ in range(hold):
                    writer.send(held)
                bar.update(hold)
                written += len(frame_steps(len(trajectory) - 1, every)) + hold
    finally:
        writer.close()
        view.close()
    return written


def write_grid_png(genome, world: World, path, trials: int = 10, seed: int = 0,
                   simulator: BatchSimulator | None = None, lamps: int | None = None, progress: bool = False) -> dict:
    """The success test drawn over the arena into a PNG; returns protocol.success_rate's dict
    (lamps: protocol.lamp_success_rate's over that many lamp positions, the lamps drawn).
    progress: the test's runs counted on stderr (khepmj.progress.stage)."""
    path = Path(path)
    if path.suffix.lower() != ".png":
        raise KhepmjError(f"picture file {path}: give a name ending in .png")
    if trials < 1:
        raise KhepmjError(f"trials {trials}: give 1 or more")
    sim = simulator or BatchSimulator(world)
    if lamps is not None:
        result = lamp_success_rate(genome, world, lamps, trials, seed, sim.evaluate, sim.goal_radius_mm, progress)
        path.parent.mkdir(parents=True, exist_ok=True)
        save_png(grid_figure(world, result, [], sim.goal_radius_mm), path)
        return result
    result = success_rate(genome, world, trials=trials, seed=seed, simulator=sim, progress=progress)
    picks = (np.arange(GRID_PATHS) * 100) // GRID_PATHS
    jobs = test_jobs(world, 1, seed, goal_radius_mm=sim.goal_radius_mm).take(picks)  # trial 0 from these points
    paths = sim.evaluate(_controllers(genome), jobs, trajectory=True).trajectories
    path.parent.mkdir(parents=True, exist_ok=True)
    save_png(grid_figure(world, result, paths, sim.goal_radius_mm), path)
    return result


class _Captions:
    """The lines written on a frame: which start, the step and the fitness so far (and a tree's
    rule in force, wrapped at `wrap` characters)."""

    def __init__(self, world: World, sim: BatchSimulator, trajectory: np.ndarray, k: int, n: int, goal=None,
                 rules: list[str] | None = None, wrap: int = 60):
        self.rules, self.wrap = rules, wrap
        x, y, h = trajectory[0]
        self.head = f"start {k + 1}/{n} ({x:.0f}, {y:.0f}) mm {np.degrees(h):.0f} deg"
        goal = world.goal_mm if goal is None else goal
        if goal is not world.goal_mm:
            self.head += f", lamp ({goal[0]:.0f}, {goal[1]:.0f})"
        self.dist = np.hypot(trajectory[:, 0] - goal[0], trajectory[:, 1] - goal[1])
        self.goal_radius = sim.goal_radius_mm
        self.max_steps = sim.max_steps

    def at(self, step: int) -> list[str]:
        d = self.dist[step]
        f = float(fitness(d, step, d < self.goal_radius, self.max_steps))  # as if it stopped here
        return [self.head, f"step {step}/{self.max_steps}  fitness {f:.1f}"] + self._rule(step)

    def _rule(self, step: int) -> list[str]:
        if self.rules is None:
            return []
        return textwrap.wrap(self.rules[min(step, len(self.rules) - 1)], self.wrap)

    def final(self, outcomes: Outcomes, k: int) -> list[str]:
        steps, f = int(outcomes.steps[k]), float(outcomes.fitness[k])
        if outcomes.reached[k]:
            end = f"reached the lamp in {steps} steps"
        else:
            end = f"{steps} steps, {outcomes.final_distance_mm[k]:.0f} mm from the lamp"
        return [self.head, f"{end}  fitness {f:.1f}"]


def _check_out(path) -> Path:
    path = Path(path)
    if path.suffix.lower() not in SUFFIXES:
        raise KhepmjError(f"output file {path}: give a name ending in {' or '.join(SUFFIXES)}")
    path.parent.mkdir(parents=True, exist_ok=True)
    return path.with_suffix(path.suffix.lower()) if path.suffix != path.suffix.lower() else path


def _check_size(size) -> tuple[int, int]:
    width, height = (int(v) for v in size)
    if not (16 <= width <= MAX_SIZE and 16 <= height <= MAX_SIZE):
        raise KhepmjError(f"size {width}x{height}: width and height must be 16 to {MAX_SIZE} pixels")
    return width, height


def _top_down_camera(world: World, aspect: float) -> mujoco.MjvCamera:
    """A free camera straight above the arena's centre, far enough to see all its walls."""
    lo, hi = (corner / 1000.0 for corner in plan_bounds_mm(world))
    half = (hi - lo) / 2
    tan_half = np.tan(np.radians(world.model.vis.global_.fovy) / 2)  # fovy is vertical
    camera = mujoco.MjvCamera()
    camera.type = mujoco.mjtCamera.mjCAMERA_FREE
    camera.lookat[:] = (*(lo + half), 0.0)
    camera.elevation = -90.0
    camera.azimuth = 90.0  # +x to the right, +y up in the picture
    camera.distance = max(half[1] / tan_half, half[0] / (tan_half * aspect)) * 1.02 + WALL_TOP_M
    return camera


def _caption(image: np.ndarray, lines: list[str]) -> np.ndarray:
    """White text on a dark band across the top of the frame."""
    height = image.shape[0]
    font = ImageFont.load_default(size=max(8, height // 32))
    picture = Image.fromarray(image)
    draw = ImageDraw.Draw(picture, "RGBA")
    line_h = font.size + 2
    draw.rectangle((0, 0, image.shape[1], 2 + line_h * len(lines)), fill=(0, 0, 0, 150))
    for i, text in enumerate(lines):
        draw.text((3, 1 + i * line_h), text, fill=(255, 255, 255, 255), font=font)
    return np.asarray(picture)


def _open_writer(path: Path, size: tuple[int, int], fps: float):
    """A generator that takes (H, W, 3) uint8 frames and streams them into ffmpeg."""
    if path.suffix == ".gif":
        # one palette per frame, so frames stream instead of waiting for a global palette
        options = dict(codec="gif", pix_fmt_out="pal8", output_params=[
            "-filter_complex", "split[a][b];[a]palettegen=stats_mode=single[p];[b][p]paletteuse=new=1",
            "-loop", "0"])
    else:
        options = dict(codec="libx264", pix_fmt_out="yuv420p", quality=7)
    writer = imageio_ffmpeg.write_frames(str(path), size, fps=fps, macro_block_size=1,
                                         ffmpeg_log_level="error", **options)
    writer.send(None)  # start ffmpeg
    return writer
