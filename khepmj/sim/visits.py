"""The states a controller visits: every control step's readings along the evaluator's own episodes.

`visit` steps jobs as BatchSimulator's numpy loop does (the same LockstepBatch, readings,
actions and physics, so the same outcomes bit for bit) and records, for every step of every
robot, the 16 readings the controller saw, the action it took, the action an MLP (the
teacher) would have taken there and, for a tree, the leaf in force. khepmj.explain fits trees
on these states (DAgger) and measures agreement on them; khepmj.viz.render captions a tree's
video with the rule in force.
"""

from dataclasses import dataclass

import numpy as np

from khepmj.sim import controller
from khepmj.sim.simulator import BatchSimulator, Jobs, LockstepBatch, Outcomes
from khepmj.sim.tree import TreeController


@dataclass
class Visits:
    """One row per (robot, control step) before the robot stopped, in step order."""

    job: np.ndarray          # (N,) job index
    step: np.ndarray         # (N,) control step
    pose: np.ndarray         # (N, 3) x mm, y mm, heading rad when the readings were taken
    action: np.ndarray       # (N,) the action taken
    teacher: np.ndarray | None  # (N,) the teacher MLP's action on the same readings
    leaf: np.ndarray | None  # (N,) the tree's leaf in force
    ir: np.ndarray | None    # (N, 8) IR counts (None unless asked for)
    light: np.ndarray | None  # (N, 8) light readings
    outcomes: Outcomes


def visit(sim: BatchSimulator, driver, jobs: Jobs, teacher=None, readings: bool = True) -> Visits:
    """Run `driver` (an MLP genome or a TreeController) from every job, recording each step.

    teacher: a genome whose MLP labels every state (default: the driver, when it is a genome).
    Jobs name genome index 0: one controller drives them all. Runs on this process's core.
    """
    tree = driver if isinstance(driver, TreeController) else None
    mlp = teacher if tree is not None else (driver if teacher is None else teacher)
    if tree is None and teacher is not None:
        raise ValueError("an MLP driver is its own teacher")
    w_in = w_out = None
    if mlp is not None:
        genome = controller.check_genomes(mlp)[:1]
        w_in, w_out = controller.split(genome)
    sim.check_jobs(tree if tree is not None else genome, jobs)
    n = len(jobs)
    out = Outcomes.empty(n, sim.max_steps, False)
    rows: list[tuple] = []
    if n:
        batch = LockstepBatch(sim, None if w_in is None else w_in[jobs.genome],
                              None if w_out is None else w_out[jobs.genome], jobs, tree=tree)
        for step in batch.episodes(out):
            ir, light, motor_u = batch.readings(step)
            taught = None
            if batch.w_in is not None:
                taught = controller.actions(controller.outputs(batch.w_in, batch.w_out, controller.inputs(ir, light)))
            leaf = None if tree is None else tree.leaves(ir, light)
            action = taught if tree is None else tree.action[leaf]
            rows.append((batch.index.copy(), np.full(len(action), step), batch.pose_array(), action, taught, leaf,
                         ir if readings else None, light if readings else None))
            batch.apply(controller.wheel_speeds(action, motor_u))  # as LockstepBatch.advance
    return Visits(*(_stack([r[i] for r in rows]) for i in range(8)), outcomes=out)


def _stack(parts):
    if not parts or parts[0] is None:
        return None
    return np.concatenate(parts)
