"""Motion calibrated to Khepera Simulator 2.0: 5 mm per forward step, 0.2 rad per turn step, on every model."""

import numpy as np
import pytest

from khepmj.sim import controller
from khepmj.sim.simulator import BatchSimulator, Jobs, LockstepBatch
from khepmj.world import motion


def _drive(world, action, steps=40, start=(500.0, 500.0, 0.3)):
    sim = BatchSimulator(world, threads=1, noise=False)
    jobs = Jobs.make(0, *start, 0)
    w_in, w_out = controller.split(np.zeros((1, controller.GENOME_LENGTH)))
    batch = LockstepBatch(sim, w_in, w_out, jobs)
    poses, heights = [batch.pose_array()[0]], []
    q = world.qpos_offset + world.base_qpos
    for _ in range(steps):
        batch.apply(controller.wheel_speeds(np.array([action]), None))
        poses.append(batch.pose_array()[0])
        # the planar base has no height: it never leaves the plane
        heights.append(batch.state[0, q + 2] * 1000 if world.robot_model != "planar" else 0.0)
    return np.array(poses), np.array(heights), batch


def test_forward_moves_5mm_per_step(model_empty_world):
    poses, heights, _ = _drive(model_empty_world, motion.FORWARD)
    step = np.hypot(*np.diff(poses[:, :2], axis=0).T)
    assert np.median(step[5:]) == pytest.approx(5.0, rel=0.10)
    direction = np.arctan2(*(poses[-1, 1::-1] - poses[5, 1::-1]))
    assert abs(np.angle(np.exp(1j * (direction - 0.3)))) < 0.05, "forward is along the heading"
    assert np.abs(heights).max() < 3.0


def test_back_is_forward_reversed(model_empty_world):
    fwd, _, _ = _drive(model_empty_world, motion.FORWARD)
    back, _, _ = _drive(model_empty_world, motion.BACK)
    np.testing.assert_allclose(back[-1, :2] - back[0, :2], -(fwd[-1, :2] - fwd[0, :2]), atol=2.0)


@pytest.mark.parametrize("action,sign", [(motion.TURN_LEFT, 1), (motion.TURN_RIGHT, -1)])
def test_turns_on_the_spot(model_empty_world, action, sign):
    poses, _, _ = _drive(model_empty_world, action)
    dyaw = np.diff(np.unwrap(poses[:, 2]))
    assert np.median(dyaw[5:]) * sign == pytest.approx(0.2, rel=0.15)
    drift = np.hypot(*np.diff(poses[:, :2], axis=0).T)
    assert drift.max() < 2.0


def test_walls_stop_the_robot_upright(model_empty_world):
    """Driving into a wall for 300 steps: never through it, never flipped, never off the floor."""
    poses, heights, batch = _drive(model_empty_world, motion.FORWARD, steps=300, start=(500.0, 900.0, np.pi / 2))
    # the soft contact lets the 27.5 mm chassis press a few mm into the 20 mm wall, never through
    assert poses[:, 1].max() < 1000 - 27.5 + 6.0
    assert poses[-1, 1] > 900
    assert np.abs(heights).max() < 5.0
    if model_empty_world.robot_model == "wheeled":
        q = model_empty_world.qpos_offset + model_empty_world.base_qpos
        w, x, y, z = batch.state[0, q + 3:q + 7]
        up_z = 1 - 2 * (x * x + y * y)
        assert up_z > 0.95, "not tipped over"



def test_full_speed_reversals_every_step_are_stable(model_empty_world):
    """Forward and back in turn, every step, at full speed: the robot stays put and on the floor."""
    world = model_empty_world
    sim = BatchSimulator(world, threads=1, noise=False)
    w_in, w_out = controller.split(np.zeros((1, controller.GENOME_LENGTH)))
    batch = LockstepBatch(sim, w_in, w_out, Jobs.make(0, 500.0, 500.0, 0.3, 0))
    poses = []
    for k in range(200):
        batch.apply(controller.wheel_speeds(np.array([motion.FORWARD if k % 2 == 0 else motion.BACK]), None))
        poses.append(batch.pose_array()[0])
    poses = np.array(poses)
    assert np.isfinite(batch.state).all()
    # 1000 mm of commanded travel each way; the force-limited start of each step lets the robot
    # creep the way it went first: about 55 mm (wheeled) and 140 mm (planar) over the 200 steps
    assert np.hypot(*(poses[-1, :2] - [500.0, 500.0])) < 200.0
    assert np.abs(np.diff(np.unwrap(poses[:, 2]))).max() < 0.05, "reversals do not spin it"


def _noisy_poses(world, action, start, robots=100, steps=120, settle=20):
    """Poses (steps - settle + 1, robots, 3) of robots holding one action with the paper's motor noise."""
    from khepmj.world import noise

    sim = BatchSimulator(world, threads=1, noise=True)
    jobs = Jobs.make(0, *start, np.arange(robots))
    w_in, w_out = controller.split(np.zeros((1, controller.GENOME_LENGTH)))
    batch = LockstepBatch(sim, w_in[[0] * robots], w_out[[0] * robots], jobs)
    keys = noise.job_keys(jobs.noise_seed)
    poses = [batch.pose_array()]
    for s in range(steps):
        u = noise.uniform(keys, np.full(robots, s))[:, noise.MOTOR_CHANNELS]
        batch.apply(controller.wheel_speeds(np.full(robots, action), u))
        poses.append(batch.pose_array())
    return np.array(poses)[settle:]


@pytest.mark.parametrize("action,start,ref_sd", [
    # KS scales a translation by U[0.9, 1.1]: sd 5 x 0.2 / sqrt 12 = 0.289 mm of a 5 mm step
    (motion.FORWARD, (150.0, 500.0, 0.0), 5.0 * 0.2 / np.sqrt(12)),
    # and a turn by the mean of two U[0.95, 1.05]: sd 0.2 x 0.1 / sqrt 24 = 0.0041 rad of 0.2 rad
    (motion.TURN_LEFT, (500.0, 500.0, 0.0), 0.2 * 0.1 / np.sqrt(24)),
])
def test_motor_noise_has_the_reference_spreads(model_empty_world, action, start, ref_sd):
    """10,000 noisy steps (100 robots x 100 once moving): the robot's inertia smooths each
    step's factor into the next, so a single step varies less than KS's (measured about 0.65 of
    it) while the drift over 10 steps has KS's spread (sd of a sum of 10 independent factors)."""
    poses = _noisy_poses(model_empty_world, action, start)
    track = poses[..., 0] if action == motion.FORWARD else np.unwrap(poses[..., 2], axis=0)
    one = np.diff(track, axis=0)
    ten = (track[10:] - track[:-10])[::10]
    assert one.size == 10_000
    assert 0.5 * ref_sd < one.std() < 1.1 * ref_sd
    assert ten.std() == pytest.approx(np.sqrt(10) * ref_sd, rel=0.2)
