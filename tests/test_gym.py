"""khepmj.envs.gym and khepmj.envs.vector: Gymnasium's checker, the evaluator's job bit for bit, and N robots in
lockstep that are the single env robot by robot, across autoresets."""

import os

os.environ.setdefault("MUJOCO_GL", "egl")  # headless rendering; read when mujoco is first imported

import json  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import tomllib  # noqa: E402
import warnings  # noqa: E402
from importlib.metadata import EntryPoint  # noqa: E402
from pathlib import Path  # noqa: E402

import gymnasium as gym  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from gymnasium.utils.env_checker import check_env  # noqa: E402
from xdisplay import virtual_display, wait_for_window  # noqa: E402

from khepmj.envs.gym import ENV_ID, KheperaGymEnv  # noqa: E402
from khepmj.envs.vector import KheperaVectorEnv, run_policy  # noqa: E402
from khepmj.errors import KhepmjError  # noqa: E402
from khepmj.sim import (
    controller,  # noqa: E402
    simulator,
)
from khepmj.sim.simulator import BatchSimulator, Jobs  # noqa: E402
from khepmj.world.world import World  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
WORLD = World("corner")
NEAR_GOAL = (WORLD.goal_mm[0] - 100.0, WORLD.goal_mm[1], 0.0)  # 100 mm west of the lamp, facing it


def mlp_policy(genome: np.ndarray):
    """The genome's MLP on the observations' 16 readings (plus the bias), as the evaluator runs it."""
    w_in, w_out = controller.split(genome[None])

    def act(obs: np.ndarray) -> np.ndarray:
        x = np.concatenate([obs[:, :16], np.ones((len(obs), 1))], axis=1)
        return controller.actions(controller.outputs(np.repeat(w_in, len(obs), 0), np.repeat(w_out, len(obs), 0), x))
    return act


@pytest.fixture(scope="module")
def display():
    with virtual_display() as name:
        yield name


@pytest.mark.parametrize("kwargs", [{}, {"pose": True, "reward": "shaped"}])
def test_check_env_passes_without_warnings(kwargs, display, monkeypatch):
    monkeypatch.setenv("DISPLAY", display)  # check_env renders in every mode: "human" opens MuJoCo's viewer
    env = gym.make(ENV_ID, arena=WORLD, max_steps=40, **kwargs).unwrapped  # make gives it its spec
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env)
    assert [str(w.message) for w in caught] == []
    assert env.observation_space.shape == ((19,) if kwargs else (16,))
    assert env.action_space == gym.spaces.Discrete(4)


def test_registered_with_gymnasium_and_in_the_packaging_entry_points():
    env = gym.make(ENV_ID, arena="corner", max_steps=10)
    assert isinstance(env.unwrapped, KheperaGymEnv)
    assert isinstance(gym.make(f"khepmj.envs.gym:{ENV_ID}", arena=WORLD).unwrapped, KheperaGymEnv)
    vec = gym.make_vec(ENV_ID, num_envs=3, vectorization_mode="vector_entry_point", arena=WORLD)
    assert isinstance(vec, KheperaVectorEnv) and vec.observation_space.shape == (3, 16)
    entry = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["entry-points"]["gymnasium.envs"]
    register = EntryPoint("khepmj", entry["khepmj"], "gymnasium.envs").load()
    register()  # a second registration changes nothing
    assert gym.spec(ENV_ID).entry_point == "khepmj.envs.gym:KheperaGymEnv"


@pytest.mark.parametrize("start, reward", [(None, "fitness"), (NEAR_GOAL, "shaped")])
def test_genome_episode_is_the_evaluators_job(start, reward):
    genome = np.random.default_rng(1).normal(0.0, 2.0, controller.GENOME_LENGTH)
    if start is not None:  # hidden units at 0.5 and positive output weights: always forward, to the lamp
        genome = np.concatenate([np.zeros(controller.N_INPUTS * controller.N_HIDDEN),
                                 np.ones(controller.N_HIDDEN * controller.N_OUTPUTS)])
    env = KheperaGymEnv(WORLD, start=start, reward=reward, pose=True, max_steps=200)
    act = mlp_policy(genome)
    obs, _ = env.reset(seed=3)
    poses, total, terminated, truncated = [obs[16:]], 0.0, False, False
    while not (terminated or truncated):
        obs, r, terminated, truncated, info = env.step(act(obs[None])[0])
        poses.append(obs[16:])
        total += r
    with BatchSimulator(WORLD, max_steps=200) as sim:
        out = sim.evaluate(genome, env.dm_env.job, trajectory=True)
    assert info["steps"] == out.steps[0] and terminated == out.reached[0] and truncated != out.reached[0]
    assert np.array_equal(np.array(poses), out.trajectories[0])
    assert np.ptp(np.array(poses)[:, :2], axis=0).max() > 10.0
    if reward == "fitness":
        assert total == out.fitness[0]
    else:
        assert out.reached[0] and total == pytest.approx(out.fitness[0] - 0.1 * (700.0 - 100.0), abs=1e-9)


def single_env_log(kwargs, seed, actions, mode):
    """What one KheperaGymEnv gives under these actions, reset as a vector env's robot would be."""
    env = KheperaGymEnv(WORLD, **kwargs)
    obs, _ = env.reset(seed=seed)
    log, ended = [obs], False
    for a in actions:
        if ended:  # NEXT_STEP: this step is the reset
            obs, _ = env.reset()
            log.append((obs, 0.0, False, False, None))
            ended = False
            continue
        obs, r, te, tr, _ = env.step(a)
        final = None
        if (te or tr) and mode == "SameStep":
            final, (obs, _) = obs, env.reset()
        ended = (te or tr) and mode == "NextStep"
        log.append((obs, r, te, tr, final))
    return log


@pytest.mark.parametrize("mode", ["NextStep", "SameStep"])
@pytest.mark.parametrize("kwargs", [{"max_steps": 25, "pose": True},
                                    {"max_steps": 40, "start": NEAR_GOAL, "reward": "shaped"}])
def test_vector_robots_are_the_single_env_across_autoresets(mode, kwargs):
    n, steps = 3, 80
    rng = np.random.default_rng(0)
    actions = rng.integers(0, 4, (steps, n))
    if "start" in kwargs:
        actions[rng.random((steps, n)) < 0.7] = 0  # mostly forward: some robots reach the lamp
    vec = KheperaVectorEnv(n, WORLD, autoreset_mode=mode, **kwargs)
    obs, _ = vec.reset(seed=5)
    logs = [[obs[i]] for i in range(n)]
    for a in actions:
        obs, r, te, tr, info = vec.step(a)
        final = info.get("final_obs", [None] * n)
        for i in range(n):
            logs[i].append((obs[i], r[i], te[i], tr[i], final[i]))
    ends = {"terminated": 0, "truncated": 0}
    for i in range(n):
        single = single_env_log(kwargs, 5 + i, actions[:, i], mode)
        assert np.array_equal(single[0], logs[i][0])
        for s, v in zip(single[1:], logs[i][1:], strict=True):
            assert all((a is None and b is None) or np.array_equal(a, b) for a, b in zip(s, v))
        ends["terminated"] += sum(e[2] for e in single[1:])
        ends["truncated"] += sum(e[3] for e in single[1:])
    # the comparison covers autoresets: every robot ended episodes, of the kind this start gives
    assert ends["truncated" if "start" not in kwargs else "terminated"] >= n


def test_vector_seeds_and_bad_input():
    vec = KheperaVectorEnv(2, WORLD, max_steps=5)
    a, _ = vec.reset(seed=[7, 8])
    b, _ = vec.reset(seed=7)
    assert np.array_equal(a, b) and not np.array_equal(a[0], a[1])
    for bad in ([0, 4], [0], [0.5, 1.0]):
        with pytest.raises(KhepmjError, match="forward"):
            vec.step(np.array(bad))
    with pytest.raises(KhepmjError, match="NextStep, SameStep"):
        KheperaVectorEnv(2, WORLD, autoreset_mode="Disabled")
    with pytest.raises(KhepmjError, match="obstacle_block"):
        KheperaVectorEnv(2, WORLD, start=(280.0, 320.0, 0.0))
    with pytest.raises(KhepmjError, match="call reset"):
        KheperaGymEnv(WORLD).step(0)


def test_a_blow_up_truncates_the_episode(monkeypatch):
    calls = {"n": 0}
    real = simulator.blew_up

    def blows_at_third_step(before, after):
        calls["n"] += 1
        out = real(before, after)
        return out | (calls["n"] == 3)
    monkeypatch.setattr(simulator, "blew_up", blows_at_third_step)
    env = KheperaGymEnv(WORLD, max_steps=50)
    env.reset(seed=0)
    results = [env.step(0) for _ in range(3)]
    assert [r[3] for r in results] == [False, False, True] and results[2][4]["unstable"]
    assert results[2][1] == 0.0 and not results[2][2]
    calls["n"] = 0
    vec = KheperaVectorEnv(1, WORLD, max_steps=50)
    vec.reset(seed=0)
    steps = [vec.step(np.array([0])) for _ in range(4)]
    assert steps[2][3][0] and steps[2][4]["unstable"][0] and steps[2][1][0] == 0.0
    assert not steps[3][3][0] and steps[3][1][0] == 0.0  # the next step restarts it


def test_run_policy_of_a_genome_is_the_evaluator():
    """The bridge the RL baseline's test goes through: a policy of the observations, scored as evaluate scores."""
    genome = np.random.default_rng(2).normal(0.0, 2.0, controller.GENOME_LENGTH)
    rng = np.random.default_rng(4)
    pts = WORLD.sample_free(rng, 5)
    jobs = Jobs.make(0, np.append(pts[:, 0], NEAR_GOAL[0]), np.append(pts[:, 1], NEAR_GOAL[1]),
                     rng.uniform(-np.pi, np.pi, 6), np.arange(6))
    with BatchSimulator(WORLD, threads=1, max_steps=150, native=False) as sim:
        out = run_policy(sim, jobs, mlp_policy(genome))
        ref = sim.evaluate(genome, jobs)
    assert np.array_equal(out.steps, ref.steps) and np.array_equal(out.final_distance_mm, ref.final_distance_mm)
    assert np.array_equal(out.reached, ref.reached) and len(set(out.steps.tolist())) > 1


def test_render_rgb_array():
    env = KheperaGymEnv(WORLD, render_mode="rgb_array", width=64, height=48)
    env.reset(seed=0)
    frame = env.render()  # the off-screen back end is the environment's own choice (khepmj.viz.gl)
    assert frame.shape == (48, 64, 3) and frame.dtype == np.uint8 and frame.std() > 5.0


# a fresh process, as a new user's: MUJOCO_GL never set, no display, gymnasium.make by the id
RGB_ARRAY_SCRIPT = """
import gymnasium, numpy as np
import khepmj.envs.gym
env = gymnasium.make("khepmj/Khepera-v0", arena="corner", render_mode="rgb_array", width=80, height=60)
env.reset(seed=0)
frame = env.render()
print(frame.shape, frame.dtype, len(np.unique(frame.reshape(-1, 3), axis=0)))
"""


def test_rgb_array_renders_without_mujoco_gl_and_prints_nothing_else():
    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "PYOPENGL_PLATFORM", "DISPLAY")}
    done = subprocess.run([sys.executable, "-c", RGB_ARRAY_SCRIPT], env=env, cwd=ROOT, capture_output=True,
                          text=True, timeout=300)
    assert done.returncode == 0 and done.stderr == "", done.stderr  # no GLFW warning, nothing at all
    words = done.stdout.split()
    assert " ".join(words[:3]) == "(60, 80, 3)" and words[3] == "uint8" and int(words[4]) > 20  # not one colour


HUMAN_SCRIPT = """
import json, time, gymnasium
import khepmj.envs.gym
env = gymnasium.make("khepmj/Khepera-v0", arena="corner", render_mode="human", pose=True, max_steps=80)
obs, _ = env.reset(seed=4)
began, poses, over = time.perf_counter(), [obs[16:].tolist()], False
while not over:
    obs, _, terminated, truncated, _ = env.step(0 if len(poses) % 10 else 3)
    poses.append(obs[16:].tolist())
    over = terminated or truncated
print(json.dumps({"poses": poses, "seconds": time.perf_counter() - began, "render": env.render()}))
env.close()
"""


def test_human_mode_shows_the_episode_in_mujocos_viewer_in_real_time(display):
    env = {k: v for k, v in os.environ.items() if k != "MUJOCO_GL"}
    env.update(DISPLAY=display, PYTHONPATH=str(ROOT))
    proc = subprocess.Popen([sys.executable, "-c", HUMAN_SCRIPT], env=env, cwd=ROOT, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    wait_for_window(display, "MuJoCo")  # MuJoCo's viewer, not pygame's window
    out, err = proc.communicate(timeout=300)
    assert proc.returncode == 0 and "Traceback" not in err and "pygame" not in err, err
    result = json.loads(out.splitlines()[-1])
    assert result["render"] is None  # human mode draws; render() returns nothing
    steps = len(result["poses"]) - 1
    assert steps == 80 and result["seconds"] >= 0.9 * steps / 100  # paced: 100 control steps a second
    plain = KheperaGymEnv(WORLD, pose=True, max_steps=80)  # the same episode without a window
    obs, _ = plain.reset(seed=4)
    poses = [obs[16:].tolist()]
    for k in range(1, steps + 1):
        poses.append(plain.step(0 if k % 10 else 3)[0][16:].tolist())
    assert poses == result["poses"]
