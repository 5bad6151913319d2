"""PPO (Stable-Baselines3) from random free starts, scored by the paper's test (100 starts x 10 trials, greedy).

    khepmj rl --out runs/ppo-mlp17-s0 --steps 5M --policy mlp17 --seed 0

Writes config.json, model.zip, curve.json (success rate against environment steps) and
result.json into --out; run the same command again to resume a stopped run. Needs the [rl]
extra (pip install -e '.[rl]').
"""


import re
from pathlib import Path

from khepmj.cli.common import parser as cli_parser
from khepmj.cli.common import refuse_under_file
from khepmj.errors import KhepmjError
from khepmj.world.motion import ROBOT_MODEL_NAMES

# what khepmj.rl.ppo.train writes into --out (with its temporary files): a folder holding anything else is
# no PPO run, and resuming into it would mix a PPO run into another's files
PPO_FILES = ("config.json", "model.zip", "curve.json", "result.json", "config.tmp", "curve.tmp", "result.tmp",
             "model-tmp.zip")
POLICY_NAMES = ("mlp17", "64x64")  # khepmj.rl.ppo.POLICIES, named here so --help needs no torch


def env_steps(text: str) -> int:
    """'20000', '5M', '2.5e6', '500k' -> a positive number of environment steps."""
    m = re.fullmatch(r"\s*([-+]?[0-9]*\.?[0-9]+(?:e[0-9]+)?)\s*([kKmM]?)\s*", text)
    if not m:
        raise KhepmjError(f"--steps {text!r}: not a number of environment steps (e.g. 20000, 500k, 5M)")
    value = float(m.group(1)) * {"": 1, "k": 1e3, "m": 1e6}[m.group(2).lower()]
    if value < 1 or value != int(value):
        raise KhepmjError(f"--steps {text!r}: must be a positive whole number of environment steps")
    return int(value)


def main(argv=None):
    p = cli_parser("rl", __doc__)
    p.add_argument("--out", type=Path, required=True, help="the run folder (resumed when it holds this run)")
    p.add_argument("--steps", default="1M", help="training budget in environment (control) steps: 20000, 5M ...")
    p.add_argument("--policy", default="mlp17", help=f"one of {', '.join(POLICY_NAMES)}")
    p.add_argument("--seed", default="0", help="seed of PPO and of the episodes")
    p.add_argument("--arena", default="paper")
    p.add_argument("--model", default="planar",
                   help="robot model, wheeled, upright or planar (the paper study's: planar)")
    p.add_argument("--reward", default="shaped", help="fitness (at the last step) or shaped (khepmj.envs.dm)")
    p.add_argument("--envs", default="32", help="robots stepped in lockstep")
    p.add_argument("--rollout-steps", default="512", help="steps per robot between PPO updates (PPO's n_steps)")
    p.add_argument("--curve-points", default="10", help="times the policy is tested during training")
    p.add_argument("--trials", default="10", help="trials per test start point (paper: 10; fewer for smoke tests)")
    p.add_argument("--max-steps", default="2000", help="episode length (paper: 2000; shorter for smoke tests)")
    args = p.parse_args(argv)

    budget = env_steps(args.steps)
    seed, envs, points = _count(args.seed, "--seed", 0), _count(args.envs, "--envs"), \
        _count(args.curve_points, "--curve-points")
    rollout = _count(args.rollout_steps, "--rollout-steps")
    trials, max_steps = _count(args.trials, "--trials"), _count(args.max_steps, "--max-steps")
    if args.policy not in POLICY_NAMES:
        raise KhepmjError(f"--policy {args.policy!r}: not one of {', '.join(POLICY_NAMES)}")
    if args.model not in ROBOT_MODEL_NAMES:
        raise KhepmjError(f"--model {args.model!r}: not one of {', '.join(ROBOT_MODEL_NAMES)}")
    if args.reward not in ("fitness", "shaped"):
        raise KhepmjError(f"--reward {args.reward!r}: not one of fitness, shaped")
    if points > budget:
        raise KhepmjError(f"--curve-points {points}: more than the {budget} environment steps of --steps")

    from khepmj.world.world import World

    world = World(args.arena, model=args.model)  # an unknown arena stops here, before anything is written
    settings = {"budget": budget, "policy": args.policy, "seed": seed, "envs": envs, "rollout_steps": rollout,
                "reward": args.reward, "max_steps": max_steps, "trials": trials, "curve_points": points,
                "arena": str(world.arena_path.name), "model": world.robot_model}
    check_out(args.out, settings)
    from khepmj.rl import ppo as rl

    result = rl.train(args.out, world, settings, progress=lambda line: print(line, flush=True))
    print(f"success rate {result['success_rate']:.3f} after {result['env_steps']:,} environment steps "
          f"({args.out / 'result.json'})")
    return 0


def check_out(out: Path, settings: dict) -> None:
    """--out is new, empty, or a PPO run of these same settings (its config.json, which khepmj.rl.ppo.train
    resumes): anything else (an evolution run, a study, a file) is refused before anything is written there."""
    import json

    refuse_under_file("--out", out)
    if not out.exists():
        return
    if not out.is_dir():
        raise KhepmjError(f"--out {out}: exists and is not a folder (give a new or empty folder, or a PPO run "
                          "to resume)")
    if not any(out.iterdir()):
        return
    config = out / "config.json"
    others = sorted(p.name for p in out.iterdir() if p.name not in PPO_FILES)
    if others or not config.is_file():
        what = f"holds {others[0]}, which khepmj rl does not write" if others else "holds no config.json"
        raise KhepmjError(f"--out {out}: {what}: not a PPO run to resume (give a new or empty folder, or a "
                          "PPO run of the same settings)")
    try:
        old = json.loads(config.read_text())
    except (OSError, ValueError) as exc:
        raise KhepmjError(f"--out {out}: its config.json is not readable JSON ({exc}): not a PPO run of "
                          "khepmj rl") from None
    if not isinstance(old, dict):
        raise KhepmjError(f"--out {out}: its config.json is not a mapping of settings: not a PPO run of khepmj rl")
    if old != settings:
        changed = sorted(k for k in set(old) | set(settings) if old.get(k) != settings.get(k))
        raise KhepmjError(f"--out {out} holds a run with other settings ({', '.join(changed)} differ): "
                          "give another --out, or the same settings to resume it")


def _count(text: str, flag: str, least: int = 1) -> int:
    try:
        value = int(text)
    except ValueError:
        raise KhepmjError(f"{flag} {text!r}: not a whole number") from None
    if value < least:
        raise KhepmjError(f"{flag} {value}: must be at least {least}")
    return value

