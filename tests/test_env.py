"""khepmj.envs.dm: dm_env's conformance tests, and an episode is the evaluator's job bit for bit."""

import os

os.environ.setdefault("MUJOCO_GL", "egl")  # headless rendering; read when mujoco is first imported

import subprocess  # noqa: E402
import sys  # noqa: E402
import unittest  # noqa: E402
from pathlib import Path  # noqa: E402

import dm_env  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from dm_env import test_utils  # noqa: E402

from khepmj.envs.dm import KheperaEnv  # noqa: E402
from khepmj.errors import KhepmjError  # noqa: E402
from khepmj.fitness import B_MM, A  # noqa: E402
from khepmj.sim import controller  # noqa: E402
from khepmj.sim.simulator import BatchSimulator, Jobs  # noqa: E402
from khepmj.world.world import World  # noqa: E402

WORLD = World("corner")  # its obstacle_block and open floor are named below
SHORT = 50  # steps per episode in the conformance tests: two episodes end in each sequence
NEAR_GOAL = (WORLD.goal_mm[0] - 100.0, WORLD.goal_mm[1], 0.0)  # 100 mm west of the lamp, facing it


class DiscreteConformance(test_utils.EnvironmentTestMixin, unittest.TestCase):
    def make_object_under_test(self):
        return KheperaEnv(WORLD, random=0, max_steps=SHORT)

    def make_action_sequence(self):
        for a in np.random.default_rng(1).integers(0, 4, size=2 * SHORT + 10):
            yield np.int64(a)


class OutputsShapedConformance(test_utils.EnvironmentTestMixin, unittest.TestCase):
    def make_object_under_test(self):
        return KheperaEnv(WORLD, random=1, max_steps=SHORT, action="outputs", reward="shaped")

    def make_action_sequence(self):
        yield from np.random.default_rng(2).uniform(0.0, 1.0, size=(2 * SHORT + 10, 2))


def forward_genome() -> np.ndarray:
    """Hidden units at 0.5 and positive output weights: both outputs high, always forward."""
    w_in = np.zeros((controller.N_INPUTS, controller.N_HIDDEN))
    w_out = np.ones((controller.N_HIDDEN, controller.N_OUTPUTS))
    return np.concatenate([w_in.ravel(), w_out.ravel()])


def run_controller(env: KheperaEnv, genome: np.ndarray, action: str):
    """One episode with the genome's MLP choosing each action from the observation."""
    w_in, w_out = controller.split(genome[None])
    ts = env.reset()
    poses, rewards = [ts.observation["pose"]], []
    while not ts.last():
        obs = ts.observation
        out = controller.outputs(w_in, w_out, controller.inputs(obs["ir"][None], obs["light"][None]))
        ts = env.step(out[0] if action == "outputs" else controller.actions(out)[0])
        poses.append(ts.observation["pose"])
        rewards.append(ts.reward)
    return ts, np.array(poses), np.array(rewards)


@pytest.mark.parametrize("genome_kind, action, reward, max_steps", [
    ("random", "discrete", "fitness", 200),
    ("forward", "discrete", "fitness", 200),
    ("forward", "outputs", "shaped", 200),
])
def test_episode_is_the_evaluators_job(genome_kind, action, reward, max_steps):
    if genome_kind == "random":
        genome = np.random.default_rng(1).normal(0.0, 2.0, controller.GENOME_LENGTH)
        env = KheperaEnv(WORLD, random=11, max_steps=max_steps, action=action, reward=reward)
    else:
        genome = forward_genome()
        env = KheperaEnv(WORLD, start=NEAR_GOAL, random=12, max_steps=max_steps, action=action,
                         reward=reward)
    last, poses, rewards = run_controller(env, genome, action)
    x, y, h = env.start
    with BatchSimulator(WORLD, max_steps=max_steps) as sim:
        out = sim.evaluate(genome, Jobs.make(0, x, y, h, env.noise_seed), trajectory=True)
    assert env.steps == out.steps[0]
    assert (last.step_type, last.discount) == (dm_env.StepType.LAST, 0.0 if out.reached[0] else 1.0)
    assert env.distance_mm == out.final_distance_mm[0]
    assert np.array_equal(poses, out.trajectories[0])  # every pose, bit for bit
    assert np.ptp(poses[:, :2], axis=0).max() > 10.0  # the robot moved: the comparison means something
    if genome_kind == "forward":
        assert out.reached[0] and env.steps < 30
    else:
        assert not out.reached[0] and env.steps == max_steps
    if reward == "fitness":
        assert np.all(rewards[:-1] == 0.0) and rewards[-1] == out.fitness[0]
    else:  # the shaped return is the fitness less a constant of the start
        assert rewards.sum() + A * (B_MM - 100.0) == pytest.approx(out.fitness[0], abs=1e-9)


def test_planar_episode_is_the_evaluators_job(planar_corner_world):
    """The environment on the planar model: the same poses as the evaluator's job, bit for bit."""
    genome = np.random.default_rng(3).normal(0.0, 2.0, controller.GENOME_LENGTH)
    env = KheperaEnv(planar_corner_world, random=5, max_steps=150)
    last, poses, _ = run_controller(env, genome, "discrete")
    x, y, h = env.start
    with BatchSimulator(planar_corner_world, max_steps=150) as sim:
        out = sim.evaluate(genome, Jobs.make(0, x, y, h, env.noise_seed), trajectory=True)
    assert env.steps == out.steps[0]
    assert np.array_equal(poses, out.trajectories[0])
    assert np.ptp(poses[:, :2], axis=0).max() > 10.0
    assert env.render(48, 64).shape == (48, 64, 3)
    assert KheperaEnv("empty", model="planar", random=0).world.robot_model == "planar"


def episodes(env: KheperaEnv, n: int, actions: np.ndarray):
    """Starts, noise seeds and every observation of n episodes under a fixed action sequence."""
    starts, seeds, obs = [], [], []
    for _ in range(n):
        ts = env.reset()
        starts.append(env.start)
        seeds.append(env.noise_seed)
        for a in actions:
            obs.append(np.concatenate(list(ts.observation.values())))
            if ts.last():
                break
            ts = env.step(a)
    return starts, seeds, np.array(obs)


def test_same_seed_same_episodes_and_different_seeds_differ():
    actions = np.random.default_rng(3).integers(0, 4, size=20)
    a = episodes(KheperaEnv(WORLD, random=7, max_steps=20), 2, actions)
    b = episodes(KheperaEnv(WORLD, random=7, max_steps=20), 2, actions)
    c = episodes(KheperaEnv(WORLD, random=8, max_steps=20), 2, actions)
    assert a[0] == b[0] and a[1] == b[1] and np.array_equal(a[2], b[2])
    assert a[0][0] != a[0][1] and a[1][0] != a[1][1]  # successive episodes are new draws
    assert a[0][0] != c[0][0] and a[1][0] != c[1][0]
    g1 = episodes(KheperaEnv(WORLD, random=np.random.default_rng(4), max_steps=20), 1, actions)
    g2 = episodes(KheperaEnv(WORLD, random=np.random.default_rng(4), max_steps=20), 1, actions)
    assert g1[0] == g2[0] and np.array_equal(g1[2], g2[2])
    for x, y, _ in a[0] + c[0]:
        WORLD.check_start(x, y)


def test_noise_seed_drives_the_readings():
    def first_ir(seed):
        return KheperaEnv(WORLD, start=(150.0, 850.0, 1.0), noise_seed=seed).reset().observation["ir"]
    assert np.array_equal(first_ir(1), first_ir(1))
    assert not np.array_equal(first_ir(1), first_ir(2))
    quiet = KheperaEnv(WORLD, start=(150.0, 850.0, 1.0), noise=False).reset().observation
    assert np.all(quiet["ir"] == 0.0) and np.all(quiet["light"] == 500.0)


@pytest.mark.parametrize("kwargs, needle", [
    ({"start": (280.0, 320.0, 0.0)}, "obstacle_block"),
    ({"start": (-100.0, 500.0, 0.0)}, "outside the walls"),
    ({"start": (NEAR_GOAL[0] + 80.0, NEAR_GOAL[1], 0.0)}, "within 50 mm of the lamp"),
    ({"start": (500.0, 500.0)}, "(x mm, y mm, heading rad)"),
    ({"action": "continuous"}, "discrete, outputs"),
    ({"reward": "sparse"}, "fitness, shaped"),
    ({"max_steps": 0}, "at least 1"),
    ({"random": "seed"}, "int seed"),
])
def test_bad_arguments_raise_khepmj_error(kwargs, needle):
    with pytest.raises(KhepmjError) as info:
        KheperaEnv(WORLD, **kwargs)
    assert needle in str(info.value)


def test_bad_action_raises_khepmj_error():
    env = KheperaEnv(WORLD, random=0)
    env.reset()
    for bad in (4, -1, 1.5, [0, 1]):
        with pytest.raises(KhepmjError, match="forward"):
            env.step(bad)


def test_render_shows_the_robot_moving():
    env = KheperaEnv(WORLD, start=(150.0, 700.0, 0.0), noise=False)
    env.reset()
    before = env.render(120, 160)  # the off-screen back end is the environment's own choice (khepmj.viz.gl)
    assert before.shape == (120, 160, 3) and before.dtype == np.uint8
    assert before.std() > 10.0 and len(np.unique(before.reshape(-1, 3), axis=0)) > 20
    for _ in range(30):
        env.step(0)
    after = env.render(120, 160)
    changed = np.any(before != after, axis=-1)
    assert changed.sum() > 20  # the robot moved 150 mm: its pixels moved
    cols = np.nonzero(changed.any(axis=0))[0]
    assert cols.max() < 160 / 2  # ... in the left part of the picture, where x < 500 mm
    assert env.render(48, 64).shape == (48, 64, 3)
    assert KheperaEnv("empty", model="planar", random=0).world.robot_model == "planar"
    with pytest.raises(KhepmjError, match="camera"):
        env.render(camera="nope")
    env.close()


def test_default_construction_draws_a_start_in_the_paper_arena():
    env = KheperaEnv()
    ts = env.reset()
    assert env.world.arena_path.name == "paper.xml" and env.max_steps == 2000
    np.testing.assert_allclose(ts.observation["pose"][:2], env.start[:2], atol=1e-9)  # mm -> m -> mm
    env.world.check_start(*env.start[:2])
    assert isinstance(env.noise_seed, int) and 0 <= env.noise_seed < 2**63
    spec = env.observation_spec()
    assert (spec["light"].minimum, spec["light"].maximum) == (47.5, 525.0)
    assert spec["pose"].minimum[0] < 0.0 < 1000.0 < spec["pose"].maximum[0] < 1100.0


# a fresh process, as a new user's: MUJOCO_GL never set, no display
RENDER_SCRIPT = """
import numpy as np
from khepmj.envs.dm import KheperaEnv
env = KheperaEnv("corner", random=0)
env.reset()
frame = env.render(60, 80)
print(frame.shape, frame.dtype, len(np.unique(frame.reshape(-1, 3), axis=0)))
"""


def test_render_needs_no_mujoco_gl_and_prints_nothing_else():
    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "PYOPENGL_PLATFORM", "DISPLAY")}
    root = Path(__file__).resolve().parent.parent
    done = subprocess.run([sys.executable, "-c", RENDER_SCRIPT], env=env, cwd=root, capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0 and done.stderr == "", done.stderr  # no GLFW warning, nothing at all
    words = done.stdout.split()
    assert " ".join(words[:3]) == "(60, 80, 3)" and words[3] == "uint8" and int(words[4]) > 20
