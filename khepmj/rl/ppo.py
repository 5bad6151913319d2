"""A reinforcement-learning baseline: PPO (Stable-Baselines3, CPU) on khepmj.envs.vector, scored by the paper's test.

The analogue of method 2: every episode starts at a random free point (heading uniform), the
robots learn from the same readings the MLP sees, and the policy is then tested as the evolved
controllers are (khepmj.sim.protocol: 100 start points x 10 trials, here with greedy actions). The
only module that imports Stable-Baselines3 and PyTorch (the optional extra `.[rl]`).
A run folder holds config.json (what was asked), model.zip (SB3's checkpoint, saved at every
point of the learning curve, so a stopped run resumes from the last one and ends as if it never
stopped), curve.json (success rate against environment steps, written as it grows) and, at the
end, result.json.
"""

import json
import os
import time
from pathlib import Path

import numpy as np

from khepmj.errors import KhepmjError

try:
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecEnv
except ImportError as exc:  # the optional extra
    raise KhepmjError(f"the RL baseline needs the [rl] extra ({exc.name} is not installed): "
                      "pip install -e '.[rl]' (a CPU build of torch is enough)") from None

from gymnasium.vector import AutoresetMode  # noqa: E402

from khepmj.envs.vector import KheperaVectorEnv, run_policy  # noqa: E402
from khepmj.sim import (
    controller,  # noqa: E402
    protocol,
)
from khepmj.sim.simulator import BatchSimulator  # noqa: E402
from khepmj.world import noise
from khepmj.world.world import World  # noqa: E402

# the MLP's size (17 tanh hidden units, for the policy and for the value) and SB3's default 64x64
POLICIES = {"mlp17": [17], "64x64": [64, 64]}
PPO_SETTINGS = {"n_epochs": 10, "learning_rate": 3e-4, "gamma": 0.99,
                "gae_lambda": 0.95, "clip_range": 0.2, "ent_coef": 0.0}


class Sb3VecEnv(VecEnv):
    """KheperaVectorEnv (autoreset in the same step) as a Stable-Baselines3 VecEnv."""

    def __init__(self, env: KheperaVectorEnv):
        if env.metadata["autoreset_mode"] is not AutoresetMode.SAME_STEP:
            raise KhepmjError("Stable-Baselines3 needs autoreset_mode=SameStep")
        self.env = env
        self.render_mode = None
        super().__init__(env.num_envs, env.single_observation_space, env.single_action_space)
        self._actions = None

    def reset(self):
        seed = self._seeds[0]  # SB3's seed() gives seed + i to robot i, as Gymnasium's reset(seed) does
        obs, _ = self.env.reset(seed=seed)
        self._reset_seeds()
        return obs

    def step_async(self, actions):
        self._actions = np.asarray(actions, dtype=np.int64).reshape(self.num_envs)

    def step_wait(self):
        obs, reward, terminated, truncated, info = self.env.step(self._actions)
        done = terminated | truncated
        infos = [{} for _ in range(self.num_envs)]
        for i in np.nonzero(done)[0]:
            infos[i] = {"terminal_observation": info["final_obs"][i],
                        "TimeLimit.truncated": bool(truncated[i] and not terminated[i])}
        return obs, reward.astype(np.float32), done, infos

    def close(self):
        self.env.close()

    def get_attr(self, attr_name, indices=None):
        if attr_name == "render_mode":
            return [None] * len(list(self._get_indices(indices)))
        raise AttributeError(attr_name)

    def set_attr(self, attr_name, value, indices=None):
        raise AttributeError(attr_name)

    def env_method(self, method_name, *args, indices=None, **kwargs):
        raise AttributeError(method_name)

    def env_is_wrapped(self, wrapper_class, indices=None):
        return [False] * len(list(self._get_indices(indices)))


def paper_test(model: PPO, world: World, max_steps: int, trials: int, seed: int = 0) -> dict:
    """protocol.success_rate of the policy's greedy actions (the genome argument is unused)."""
    sim = BatchSimulator(world, threads=1, max_steps=max_steps, native=False)

    def greedy(obs):
        return model.predict(obs, deterministic=True)[0]

    return protocol.success_rate(np.zeros(controller.GENOME_LENGTH), world, trials, seed,
                                 evaluate=lambda genomes, jobs: run_policy(sim, jobs, greedy))


def _write_json(path: Path, data) -> None:
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(data, indent=1))
    os.replace(tmp, path)


def _save_model(model: PPO, path: Path) -> None:
    tmp = path.with_name("model-tmp.zip")
    model.save(tmp)
    os.replace(tmp, path)


def train(out: Path, world: World, settings: dict, progress=print) -> dict:
    """PPO for settings['budget'] environment steps, scored at settings['curve_points'] even points.

    settings: budget, policy (a POLICIES key), seed, envs, rollout_steps (per robot, PPO's n_steps), reward,
    max_steps, trials, curve_points.
    Resumes from out/model.zip when out/config.json holds the same settings.
    """
    out.mkdir(parents=True, exist_ok=True)
    config_path, model_path, curve_path = out / "config.json", out / "model.zip", out / "curve.json"
    if config_path.exists():
        old = json.loads(config_path.read_text())
        if old != settings:
            changed = sorted(k for k in set(old) | set(settings) if old.get(k) != settings.get(k))
            raise KhepmjError(f"{out} holds a run with other settings ({', '.join(changed)} differ): "
                              "give another --out, or the same settings to resume it")
    else:
        _write_json(config_path, settings)
    torch.set_num_threads(1)  # small networks: threads only add overhead (and the machine is shared)
    vec = KheperaVectorEnv(settings["envs"], world, reward=settings["reward"], max_steps=settings["max_steps"],
                           autoreset_mode=AutoresetMode.SAME_STEP)
    env = Sb3VecEnv(vec)
    curve = json.loads(curve_path.read_text()) if curve_path.exists() and model_path.exists() else []
    if model_path.exists():
        model = PPO.load(model_path, env=env, device="cpu")
        progress(f"resumed at {model.num_timesteps:,} environment steps")
    else:
        arch = POLICIES[settings["policy"]]
        model = PPO("MlpPolicy", env, seed=settings["seed"], device="cpu", verbose=0,
                    policy_kwargs={"net_arch": {"pi": arch, "vf": arch}, "activation_fn": torch.nn.Tanh},
                    n_steps=settings["rollout_steps"],
                    batch_size=min(512, settings["rollout_steps"] * settings["envs"]),
                    **PPO_SETTINGS)
    budget, points = settings["budget"], settings["curve_points"]
    targets = [round(budget * (k + 1) / points) for k in range(points)]
    for target in targets:
        if model.num_timesteps >= target and curve and curve[-1]["target_env_steps"] >= target:
            continue
        t = time.perf_counter()
        before = model.num_timesteps
        if target > before:
            # every stretch between two curve points starts as a resumed run's does: new episodes (set_env
            # resets the robots) and the random streams seeded by where it starts, so that a run stopped and
            # resumed ends exactly as one that never stopped (model.zip holds the rest: weights, optimiser).
            # Hashed, not seed + steps: robot i's starts are drawn from (that seed) + i, so runs of seeds
            # 0, 1, 2 would share most of their robots' episodes (numpy's legacy seed must be below 2^32)
            model.set_env(env)
            model.set_random_seed(noise.derive_seed(settings["seed"], before) % 2**31)
            model.learn(target - before, reset_num_timesteps=False, progress_bar=False)
        train_s = time.perf_counter() - t
        t = time.perf_counter()
        score = paper_test(model, world, settings["max_steps"], settings["trials"])
        point = {"target_env_steps": target, "env_steps": int(model.num_timesteps),
                 "success_rate": score["success_rate"], "per_trial": score["per_trial"],
                 "train_seconds": round(train_s, 2), "test_seconds": round(time.perf_counter() - t, 2),
                 "env_steps_per_s": round((model.num_timesteps - before) / max(train_s, 1e-9), 1)}
        _save_model(model, model_path)
        curve.append(point)
        _write_json(curve_path, curve)
        progress(f"{point['env_steps']:,} env steps: success {point['success_rate']:.3f} "
                 f"({point['env_steps_per_s']:,.0f} env steps/s training, test {point['test_seconds']:.0f} s)")
    final = curve[-1]
    result = {**settings, "arena": world.arena_path.name, "model": world.robot_model,
              "success_rate": final["success_rate"], "env_steps": final["env_steps"],
              "per_trial": final["per_trial"], "curve": [(p["env_steps"], p["success_rate"]) for p in curve],
              "ppo": PPO_SETTINGS, "torch": torch.__version__, "date": time.strftime("%Y-%m-%d")}
    _write_json(out / "result.json", result)
    env.close()
    return result
