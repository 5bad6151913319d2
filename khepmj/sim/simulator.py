"""Closed-loop batched evaluation: many robots, each stopped at the goal or at max_steps.

Two loops give the same answers. The native loop (khepmj/sim/closed_loop.c, built by
khepmj.sim.native) runs each robot's whole episode in C, sensors and MLP included, on
MuJoCo's thread pool: no Python between control steps. The numpy loop, used where
no C compiler is found, with the occlusion switch, and by khepmj.envs.dm, steps all robots
in lockstep with one `mujoco.batch.Batch` call per control step and reads the sensors
and runs the MLP for the whole batch in numpy between calls, on one worker process per
core. A robot leaves the batch when it reaches the goal or runs out of steps, and stops
costing time. A job's result depends only on the job and the world (noise is keyed by
the job's seed, the MLP never mixes rows, each simulation is its own, no solver warm start).
A decision-tree controller (khepmj.sim.tree) runs in the numpy loop, wherever a genome would.
"""

import os
from dataclasses import dataclass

import mujoco
import numpy as np
from mujoco import batch as mj_batch

from khepmj.errors import KhepmjError
from khepmj.fitness import GOAL_RADIUS_MM, MAX_STEPS
from khepmj.sim import controller
from khepmj.sim import native as native_lib
from khepmj.sim.jobs import Jobs, Outcomes  # the job contract (also reached as khepmj.sim.simulator.Jobs)
from khepmj.sim.tree import TreeController
from khepmj.sim.workers import Workers
from khepmj.world import motion, noise, sensors
from khepmj.world.world import World

SHARD_MIN_JOBS = 8    # below this many jobs per core a batch stays in this process
NATIVE_CHUNK_JOBS = 128  # jobs per core in one native call (at most ~2.6 s): Ctrl-C is seen between calls
MAX_STEPS_LIMIT = 2**31 - 1  # the C loop counts steps in an int
MAX_JUMP_M = 0.1  # no control step moves the robot 100 mm: a larger jump is MuJoCo's reset (as closed_loop.c)


@dataclass(frozen=True)
class SimulatorSettings:
    """What a worker (a process, a Ray actor) needs to build the same simulator anywhere."""

    arena: str
    max_steps: int = MAX_STEPS
    goal_radius_mm: float = GOAL_RADIUS_MM
    noise: bool = True
    occlusion: bool = False
    model: str = "wheeled"  # the robot model (config key world.model)
    arenas: tuple = ()  # several arenas (khepmj.sim.layouts, the first is `arena`); () for `arena` alone

    def build(self, threads: int | None = None, world: World | None = None, native: bool | None = None):
        return BatchSimulator(world or World(self.arena, self.model), threads=threads, max_steps=self.max_steps,
                              goal_radius_mm=self.goal_radius_mm, noise=self.noise,
                              occlusion=self.occlusion, native=native)


class BatchSimulator:
    """Evaluate controllers in a world, B jobs at a time, on `threads` cores.

    native: run the C loop (None: when it builds; False: always the numpy loop). The
    numpy loop cuts a batch into one shard per core, run by worker processes
    (khepmj.sim.workers); a small batch, or threads=1, runs in this process. native_rays: how the
    C loop reads the rangefinders (khepmj.sim.native.RAY_MODES; the same readings every way).
    """

    def __init__(self, world: World | None = None, threads: int | None = None,
                 max_steps: int = MAX_STEPS, goal_radius_mm: float = GOAL_RADIUS_MM,
                 noise: bool = True, occlusion: bool = False, native: bool | None = None,
                 native_rays: str = "skip"):
        self.world = world if world is not None else World()
        if native_rays not in native_lib.RAY_MODES:
            raise KhepmjError(f"native_rays={native_rays!r} is not one of {', '.join(native_lib.RAY_MODES)}")
        self.native_rays = native_rays
        self.threads = int(threads or os.cpu_count() or 1)
        if not 1 <= int(max_steps) <= MAX_STEPS_LIMIT:
            raise KhepmjError(f"max_steps = {max_steps} is out of range (must be 1 to {MAX_STEPS_LIMIT})")
        if not (np.isfinite(goal_radius_mm) and goal_radius_mm > 0):
            raise KhepmjError(f"goal_radius_mm = {goal_radius_mm} must be a positive number of mm")
        self.max_steps = int(max_steps)
        self.goal_radius_mm = float(goal_radius_mm)
        self.noise = bool(noise)
        self.occlusion = bool(occlusion)
        # the C loop has no occlusion rays (khepmj.world.geometry's segments stay in numpy)
        self._native = native_lib.load() if native is not False and not self.occlusion else None
        if native and self._native is None:
            raise KhepmjError("the native closed loop casts no shadows: occlusion runs the numpy loop"
                              if self.occlusion else "the native closed loop is off (KHEPMJ_NATIVE=0) or could "
                              "not be built here (the line above says why)")
        self._workers = None
        if self.threads > 1 and self._native is None:
            settings = SimulatorSettings(str(self.world.arena_path), self.max_steps, self.goal_radius_mm,
                                         self.noise, self.occlusion, self.world.robot_model)
            self._workers = Workers(self.threads, _worker_simulator, (settings,))

    @property
    def loop(self) -> str:
        """Which closed loop runs: 'native' or 'numpy'."""
        return "native" if self._native is not None else "numpy"

    def close(self):
        if self._workers is not None:
            self._workers.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def check_jobs(self, genomes: np.ndarray, jobs: Jobs) -> None:
        """Refuse genome indices out of range, poses that are not finite and starts in obstacles."""
        if len(jobs) and (jobs.genome.min() < 0 or jobs.genome.max() >= len(genomes)):
            raise KhepmjError(f"job genome index out of range 0..{len(genomes) - 1}")
        finite = np.isfinite(jobs.x_mm) & np.isfinite(jobs.y_mm) & np.isfinite(jobs.heading)
        if not finite.all():
            i = int(np.argmin(finite))
            raise KhepmjError(f"job {i}: start ({jobs.x_mm[i]}, {jobs.y_mm[i]}) mm, heading {jobs.heading[i]} rad "
                              "is not finite (x, y and heading must be numbers)")
        free = self.world.is_free(jobs.x_mm, jobs.y_mm)
        if not free.all():
            i = int(np.argmin(free))
            self.world.check_start(jobs.x_mm[i], jobs.y_mm[i])
        if jobs.arena is not None and len(jobs) and (jobs.arena != 0).any():
            raise KhepmjError("jobs of several arenas run on khepmj.sim.layouts.LayoutSimulator, one world each")
        if jobs.goal_x_mm is not None:
            for goal in np.unique(jobs.goals(self.world), axis=0):
                self.world.check_goal(goal, "a job's lamp", self.goal_radius_mm)

    def evaluate(self, genomes, jobs: Jobs, trajectory: bool = False) -> Outcomes:
        """genomes: MLP genomes (G, 323), or one TreeController (khepmj.sim.tree; the numpy loop runs it)."""
        tree = isinstance(genomes, TreeController)
        genomes = genomes if tree else controller.check_genomes(genomes)
        self.check_jobs(genomes, jobs)
        n = len(jobs)
        if self._native is not None and not tree:
            # paths are stored for max_steps + 1 steps per job: smaller calls when asked for them
            chunk = (NATIVE_CHUNK_JOBS // 4 if trajectory else NATIVE_CHUNK_JOBS) * self.threads
            return Outcomes.concatenate([self._evaluate_native(genomes, jobs.take(slice(k, k + chunk)), trajectory)
                                         for k in range(0, max(n, 1), chunk)])
        if self._workers is None or n < SHARD_MIN_JOBS * self.threads:
            return self._evaluate_here(genomes, jobs, trajectory)
        # one big shard per core (numpy's cost per step is mostly fixed, so big batches
        # amortise it), dealt round-robin so that fast and slow jobs spread evenly
        rows = [np.arange(k, n, self.threads) for k in range(self.threads)]
        parts = self._workers.map("_evaluate_here", [(genomes, jobs.take(r), trajectory) for r in rows])
        return Outcomes.concatenate(parts).take(np.argsort(np.concatenate(rows), kind="stable"))

    def _evaluate_native(self, genomes: np.ndarray, jobs: Jobs, trajectory: bool) -> Outcomes:
        """Whole episodes in C on MuJoCo's thread pool (khepmj.sim.native)."""
        n = len(jobs)
        out = Outcomes.empty(n, self.max_steps, trajectory)
        if n == 0:
            return out
        m, q = self.world.model, self.world.qpos_offset
        qpos0 = self.world.initial_states(jobs.x_mm, jobs.y_mm, jobs.heading)[:, q:q + m.nq]
        lamps = None if jobs.goal_x_mm is None else sensors.job_lamps(self.world, jobs.goals(self.world))
        try:
            steps, final_m, paths, unstable = native_lib.run_episodes(
                self._native, self.world, genomes, jobs.genome, noise.job_keys(jobs.noise_seed), qpos0,
                self.max_steps, self.goal_radius_mm, self.noise, self.threads, trajectory, self.native_rays,
                job_lamps=lamps)
        except RuntimeError as exc:
            raise KhepmjError(str(exc)) from None
        # distances and headings in numpy, exactly as the numpy loop computes them
        goal = self.world.goal_mm if lamps is None else lamps[:, 0].T
        out.final_distance_mm[:] = distance_to(goal, final_m[:, 0] * 1000.0, final_m[:, 1] * 1000.0)
        out.steps[:] = steps
        out.unstable[:] = unstable
        out.reached[:] = (out.final_distance_mm < self.goal_radius_mm) & ~unstable
        if trajectory:
            for i in range(n):
                out.trajectories[i] = np.stack(self.world.poses(paths[i, :steps[i] + 1], 0), -1)
        return out

    def _evaluate_here(self, genomes: np.ndarray, jobs: Jobs, trajectory: bool) -> Outcomes:
        """The lockstep loop on this process's one core."""
        n = len(jobs)
        out = Outcomes.empty(n, self.max_steps, trajectory)
        if n == 0:
            return out
        if isinstance(genomes, TreeController):
            batch = LockstepBatch(self, None, None, jobs, tree=genomes)
        else:
            w_in, w_out = controller.split(genomes)
            batch = LockstepBatch(self, w_in[jobs.genome], w_out[jobs.genome], jobs)
        paths = np.zeros((n, self.max_steps + 1, 3)) if trajectory else None
        for step in batch.episodes(out, paths):
            batch.advance(step)
        return out


def _worker_simulator(settings: SimulatorSettings) -> BatchSimulator:
    """A worker process's own simulator: one core, the numpy loop (khepmj.sim.workers)."""
    return settings.build(threads=1, native=False)


class LockstepBatch:
    """The robots still running, in lockstep; robots that finish leave the active set.

    The physics is a `mujoco.batch.Batch` (one simulation per job, stepped on this core):
    a step of only the active simulations costs less than a `mujoco.rollout` call per
    control step (which resets and reloads each robot), with bit-identical results.
    `readings` and `apply` are the two halves of a control step, for callers (such as
    khepmj.envs.dm) that choose the wheel speeds themselves; `advance` runs the MLP between
    (or `tree`, a khepmj.sim.tree.TreeController, in place of the MLP: w_in and w_out None).
    """

    def __init__(self, sim: BatchSimulator, w_in, w_out, jobs: Jobs, tree: TreeController | None = None):
        self.sim = sim
        self.world = sim.world
        m = self.world.model
        self.index = np.arange(len(jobs))
        self.w_in, self.w_out = w_in, w_out
        self.tree = tree
        self.keys = noise.job_keys(jobs.noise_seed)
        # each job's own lamps (A, L, 2) and goal (2, A), or None: the world's for every job
        self.lamps = None if jobs.goal_x_mm is None else sensors.job_lamps(self.world, jobs.goals(self.world))
        self.goal = self.world.goal_mm if self.lamps is None else self.lamps[:, 0].T
        self._physics = mj_batch.Batch(m, nsim=len(jobs), nthread=1)
        self._qpos, self._qvel = self._physics.bind("qpos"), self._physics.bind("qvel")
        self._ctrl, self._sensordata = self._physics.bind("ctrl"), self._physics.bind("sensordata")
        self._time = self._physics.bind("time")
        start = self.world.initial_states(jobs.x_mm, jobs.y_mm, jobs.heading)
        q = self.world.qpos_offset
        self._qpos[:] = start[:, q:q + m.nq]
        self._qvel[:] = start[:, q + m.nq:q + m.nq + m.nv]
        self._physics.forward()  # the sensors at the start
        self._ids = np.arange(len(jobs), dtype=np.int32)
        self.ranges = self._sensordata[:, self.world.rangefinder_adr]
        self.unstable = np.zeros(len(jobs), dtype=bool)
        self.pose()

    @property
    def state(self) -> np.ndarray:
        """Full-physics states (A, nstate) of the active robots (time, qpos, qvel)."""
        ids = self._ids
        return np.concatenate([self._time[ids].reshape(len(ids), -1), self._qpos[ids], self._qvel[ids]], axis=1)

    def _clock(self):
        """(time (A,), base x y in m (A, 2)) of the active robots, for blew_up."""
        q = self.world.base_qpos
        return self._time[self._ids].reshape(-1), self._qpos[self._ids][:, q:q + 2]

    def pose(self):
        self.x, self.y, self.heading = self.world.poses(self._qpos[self._ids])

    def pose_array(self):
        return np.stack([self.x, self.y, self.heading], -1)

    def distance(self):
        return distance_to(self.goal, self.x, self.y)

    def finished(self, step, goal_radius, max_steps):
        self.dist = self.distance()
        return self.unstable | (self.dist < goal_radius) | (step >= max_steps)

    def episodes(self, out: Outcomes, paths: np.ndarray | None = None):
        """The lockstep loop: yields each control step while robots run; the caller moves the active
        robots one step (advance, or readings then apply) before the next. Robots that finish are
        recorded into `out` (and their poses so far into `paths`, (n, max_steps + 1, 3)) and leave."""
        step = 0
        if paths is not None:
            paths[self.index, 0] = self.pose_array()
        while True:
            done = self.finished(step, self.sim.goal_radius_mm, self.sim.max_steps)
            if done.any():
                self.record(done, out, step, paths)
                if not self.compact(~done):
                    return
            yield step
            step += 1
            if paths is not None:
                paths[self.index, step] = self.pose_array()

    def record(self, done, out: Outcomes, step, paths):
        idx = self.index[done]
        out.final_distance_mm[idx] = self.dist[done]
        out.steps[idx] = step
        out.unstable[idx] = self.unstable[done]
        out.reached[idx] = (self.dist[done] < self.sim.goal_radius_mm) & ~self.unstable[done]
        if paths is not None:
            for i in idx:
                out.trajectories[i] = paths[i, :step + 1].copy()

    def compact(self, keep) -> bool:
        if not keep.any():
            return False
        for name in ("index", "_ids", "w_in", "w_out", "keys", "ranges", "x", "y", "heading", "unstable"):
            if getattr(self, name) is not None:  # a tree's batch has no weights
                setattr(self, name, getattr(self, name)[keep])
        if self.lamps is not None:
            self.lamps = self.lamps[keep]
            self.goal = self.lamps[:, 0].T
        return True

    def restart(self, rows, jobs: Jobs) -> None:
        """New episodes in these rows of the active set, from these jobs' starts and noise seeds, as a
        fresh batch would begin them (for khepmj.envs.vector, whose robots never leave the batch)."""
        if self.lamps is not None or jobs.goal_x_mm is not None:  # the vector env's robots share the arena's lamp
            raise ValueError("LockstepBatch.restart takes jobs without their own lamps, in a batch begun without")
        ids = self._ids[rows]
        m, q = self.world.model, self.world.qpos_offset
        self._physics.reset(ids, stage=mujoco.mjtStage.mjSTAGE_NONE)
        start = self.world.initial_states(jobs.x_mm, jobs.y_mm, jobs.heading)
        self._qpos[ids] = start[:, q:q + m.nq]
        self._qvel[ids] = start[:, q + m.nq:q + m.nq + m.nv]
        self._physics.forward(ids)
        self.ranges[rows] = self._sensordata[np.ix_(ids, self.world.rangefinder_adr)]
        self.keys[rows] = noise.job_keys(jobs.noise_seed)
        self.unstable[rows] = False
        self.pose()

    def readings(self, step):
        """IR counts (A, 8), light readings (A, 8), motor-noise uniforms (A, 2) or None."""
        steps = np.full(len(self.index), step, dtype=np.int64)
        return sensors.read(self.ranges, self.x, self.y, self.heading, self.world,
                            self.keys, steps, self.sim.occlusion, self.sim.noise, self.lamps)

    def advance(self, step):
        """One control step of the controllers; returns what they read and chose (IR counts (A, 8),
        light readings (A, 8), actions (A,)), for a caller that shows them (khepmj.viz.viewer)."""
        ir, light, motor_u = self.readings(step)
        if self.tree is not None:
            actions = self.tree.actions(ir, light)
        else:
            actions = controller.actions(controller.outputs(self.w_in, self.w_out, controller.inputs(ir, light)))
        self.apply(controller.wheel_speeds(actions, motor_u))
        return ir, light, actions

    def apply(self, wheel_speeds):
        """One control step of physics with these wheel speed targets (A, 2) in rad/s (the world
        turns them into its model's actuator controls)."""
        self._ctrl[self._ids] = self.world.motor_ctrl(wheel_speeds)
        before = self._clock()
        self._physics.step(self._ids, nstep=motion.SUBSTEPS)
        # the sensors of the state the step started from, as mj_step (and rollout) record them
        self.ranges = self._sensordata[np.ix_(self._ids, self.world.rangefinder_adr)]
        self.unstable = blew_up(before, self._clock())
        self.pose()


def blew_up(before, after) -> np.ndarray:
    """Where MuJoCo reset a simulation during a control step: its time did not advance or the
    robot jumped more than MAX_JUMP_M (both given as (time (A,), base x y in m (A, 2)))."""
    (t0, xy0), (t1, xy1) = before, after
    jump_ok = (np.abs(xy1 - xy0) <= MAX_JUMP_M).all(axis=1)
    return ~(t1 > t0) | ~jump_ok


def distance_to(goal_mm, x_mm, y_mm) -> np.ndarray:
    """Distance (mm) from each point to the goal: one (2,), or one per point (2, n)."""
    return np.hypot(x_mm - goal_mm[0], y_mm - goal_mm[1])
