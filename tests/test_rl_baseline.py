"""scripts/rl_baseline.py: PPO end to end on a tiny budget where the [rl] extra is installed (and a clear
one-line refusal where it is not); bad input gives one line and exit code 2, with nothing written."""

import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SCRIPT = ROOT / "scripts" / "rl_baseline.py"
HAVE_RL = all(importlib.util.find_spec(m) is not None for m in ("torch", "stable_baselines3"))
TINY = ["--steps", "1024", "--envs", "4", "--rollout-steps", "64", "--curve-points", "2", "--trials", "1",
        "--max-steps", "60"]


def rl_baseline(*args):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run([sys.executable, str(SCRIPT), *args], capture_output=True, text=True, env=env,
                          timeout=600)


def test_tiny_budget_end_to_end(tmp_path):
    out = tmp_path / "ppo"
    res = rl_baseline("--out", str(out), *TINY)
    if not HAVE_RL:  # CI without torch: the script says what to install, in one line
        assert res.returncode == 2 and res.stderr.count("\n") == 1 and "[rl] extra" in res.stderr
        assert not out.exists()
        return
    assert res.returncode == 0, res.stderr
    result = json.loads((out / "result.json").read_text())
    curve = json.loads((out / "curve.json").read_text())
    assert 0.0 <= result["success_rate"] <= 1.0 and len(result["per_trial"]) == 1
    assert [p["target_env_steps"] for p in curve] == [512, 1024]
    assert curve[-1]["env_steps"] >= 1024 and curve[0]["env_steps"] < curve[-1]["env_steps"]
    assert result["curve"] == [[p["env_steps"], p["success_rate"]] for p in curve]
    assert (out / "model.zip").is_file()
    # the same command again finds the run finished and gives the same figures without training
    again = rl_baseline("--out", str(out), *TINY)
    assert again.returncode == 0, again.stderr
    assert json.loads((out / "result.json").read_text())["curve"] == result["curve"]
    other = rl_baseline("--out", str(out), *TINY[:-1], "80")
    assert other.returncode == 2 and "max_steps" in other.stderr and other.stderr.count("\n") == 1


@pytest.mark.parametrize("args, needle", [
    (["--arena", "nowhere"], "arena file nowhere not found"),
    (["--steps", "-5"], "positive whole number"),
    (["--steps", "lots"], "not a number of environment steps"),
    (["--policy", "huge"], "mlp17, 64x64"),
    (["--envs", "0"], "--envs 0"),
])
def test_bad_input_one_line_exit_2(tmp_path, args, needle):
    out = tmp_path / "ppo"
    res = rl_baseline("--out", str(out), *args)
    assert res.returncode == 2 and res.stderr.count("\n") == 1 and needle in res.stderr, res.stderr
    assert res.stderr.startswith("error: ") and not out.exists()


@pytest.mark.skipif(not HAVE_RL, reason="the [rl] extra (torch) is not installed; test_tiny_budget_end_to_end "
                    "checks the one-line refusal there")
def test_a_stopped_run_resumes_to_the_same_policy(tmp_path):
    from khepmj.rl import ppo as rl
    from khepmj.world.world import World

    settings = {"budget": 768, "policy": "mlp17", "seed": 3, "envs": 4, "rollout_steps": 64, "reward": "shaped",
                "max_steps": 60, "trials": 1, "curve_points": 3}
    world = World("paper", model="planar")
    whole = rl.train(tmp_path / "whole", world, settings, progress=lambda line: None)

    class Stop(Exception):
        pass

    def stop_after_first_point(line):
        if "env steps: success" in line:
            raise Stop
    with pytest.raises(Stop):  # killed just after the first curve point was saved
        rl.train(tmp_path / "stopped", world, settings, progress=stop_after_first_point)
    assert len(json.loads((tmp_path / "stopped" / "curve.json").read_text())) == 1
    resumed = rl.train(tmp_path / "stopped", world, settings, progress=lambda line: None)
    assert resumed["curve"] == whole["curve"] and resumed["per_trial"] == whole["per_trial"]
    a, b = (rl.PPO.load(tmp_path / run / "model.zip", device="cpu").policy.state_dict() for run in ("whole", "stopped"))
    assert all((a[k] == b[k]).all() for k in a)


@pytest.mark.skipif(not HAVE_RL, reason="the [rl] extra (torch) is not installed")
def test_runs_of_neighbouring_seeds_draw_other_episodes(tmp_path, monkeypatch):
    """Robot i of a vector env seeded s starts from s + i: seeds 0 and 1 must not hand their runs the same
    robots' episodes shifted by one."""
    from khepmj.rl import ppo as rl
    from khepmj.world.world import World

    seen = {}
    real_reset = rl.KheperaVectorEnv.reset

    def reset(self, *, seed=None, options=None):
        seen.setdefault(self._run, []).append(seed)
        return real_reset(self, seed=seed, options=options)
    monkeypatch.setattr(rl.KheperaVectorEnv, "reset", reset)
    world = World("paper", model="planar")
    for s in (0, 1):
        monkeypatch.setattr(rl.KheperaVectorEnv, "_run", s, raising=False)
        rl.train(tmp_path / f"s{s}", world, {"budget": 256, "policy": "mlp17", "seed": s, "envs": 4,
                                             "rollout_steps": 64, "reward": "shaped", "max_steps": 60,
                                             "trials": 1, "curve_points": 1}, progress=lambda line: None)
    robots = [{r + i for r in seen[s] if r is not None for i in range(4)} for s in (0, 1)]
    assert robots[0] and robots[1] and not robots[0] & robots[1]
