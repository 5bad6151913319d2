"""Watch a controller drive, live, in MuJoCo's viewer (khepmj.viz.viewer).

  khepmj view runs/NAME                      # test start 1 of 100, in the run's arena and robot model
  khepmj view best.npz --start 37            # test start 37 (trial 0 of `evaluate --seed 0` from there)
  khepmj view tree.npz --start 250,700,90deg --speed 2
  xvfb-run -a khepmj view runs/NAME --steps 300   # no display: drive 300 steps, print the pose as JSON

SOURCE is a run folder (its best.npz; config.yaml gives the arena, robot model, max_steps, goal
radius, noise and occlusion), a controller .npz with the key `genome`, or a decision tree
(tree.npz from khepmj explain: its arena and robot model unless told). Each episode is the
evaluator's job for that start, heading and noise seed: it ends where `evaluate` says it does.
Keys: Right / Left the next / previous test start, Enter a random start, Space pause, Backspace
restart, + / - faster / slower; the mouse turns, pans and zooms the camera (MuJoCo's own).
Without a display it says so in one line and exits 2: run it under xvfb-run, or make a video
with `khepmj render`.
"""

import argparse
import json
from pathlib import Path

from khepmj.cli.common import run
from khepmj.errors import KhepmjError
from khepmj.fitness import GOAL_RADIUS_MM, MAX_STEPS
from khepmj.world.motion import ROBOT_MODEL_NAMES

N_TEST_STARTS = 100


class _Help(argparse.ArgumentDefaultsHelpFormatter, argparse.RawDescriptionHelpFormatter):
    """Defaults in --help (those that are not "the run's", which the help says), and the description's
    examples as written."""

    def _get_help_string(self, action):
        return action.help if action.default is None else super()._get_help_string(action)


def parse_args(argv=None) -> argparse.Namespace:
    from khepmj.viz.viewer import SPEEDS

    p = argparse.ArgumentParser(prog="khepmj view", description=__doc__, formatter_class=_Help)
    p.add_argument("source", type=Path, help="a run folder holding best.npz, a controller .npz, or a tree.npz")
    p.add_argument("--arena", help="arena file or name (default: the run's, a tree's, else paper)")
    p.add_argument("--model", choices=ROBOT_MODEL_NAMES, help="robot model (default: the run's world.model, "
                   "a tree's, else wheeled)")
    p.add_argument("--start", default="1", help=f"the first episode: a test start number 1..{N_TEST_STARTS}, or "
                   "X,Y,HEADING in mm, mm and radians (0 = +x, counter-clockwise; end it with deg for "
                   "degrees, e.g. 250,700,90deg)")
    p.add_argument("--seed", type=int, default=0, help="noise seed of the test starts (as evaluate --seed: "
                   "test start K runs that test's trial 0 from point K)")
    p.add_argument("--speed", type=float, default=1.0, help=f"real-time factor (1: 100 control steps a second; "
                   f"the +/- keys step through {', '.join(f'{s:g}' for s in SPEEDS)})")
    p.add_argument("--steps", type=int, help="for scripts and tests: after N control steps of the first "
                   "episode (or its end, if sooner) close the window and print the job and the pose as JSON")
    return p.parse_args(argv)


def load_controller(source: Path):
    """The controller (an MLP genome or a TreeController) of a run folder, a controller .npz or a tree.npz,
    and the settings it was evolved under: arena, model, max_steps, goal_radius_mm, noise, occlusion
    (None where the source does not say)."""
    import numpy as np
    import yaml

    from khepmj.sim.controller import check_genomes
    from khepmj.sim.tree import is_tree_file
    from khepmj.sim.tree import load as load_tree

    settings = dict(arena=None, model=None, max_steps=None, goal_radius_mm=None, noise=None, occlusion=None)
    path = source
    if source.is_dir():
        cfg_path = source / "config.yaml"
        config = {}
        if cfg_path.is_file():
            try:
                config = yaml.safe_load(cfg_path.read_text()) or {}
            except yaml.YAMLError as exc:
                raise KhepmjError(f"{cfg_path}: not valid YAML ({str(exc).splitlines()[0]})") from None
            if not isinstance(config, dict):
                raise KhepmjError(f"{cfg_path}: must be a YAML mapping")
        evaluation = config.get("evaluation") if isinstance(config.get("evaluation"), dict) else {}
        world = config.get("world") if isinstance(config.get("world"), dict) else {}
        settings.update({k: evaluation.get(k) for k in ("max_steps", "goal_radius_mm", "noise", "occlusion")},
                        arena=_beside(config.get("arena"), source), model=world.get("model"))
        path = source / "best.npz"
        if not path.is_file():
            raise KhepmjError(f"run folder {source} has no best.npz (give a run folder or a controller .npz)")
    elif not source.is_file():
        raise KhepmjError(f"{source}: no such run folder or controller file (give a run folder holding best.npz, "
                          "a controller .npz or a tree.npz)")
    try:
        npz = np.load(path, allow_pickle=False)
    except (OSError, ValueError) as exc:
        raise KhepmjError(f"{path}: not a readable .npz file ({str(exc).splitlines()[0]})") from None
    if not isinstance(npz, np.lib.npyio.NpzFile):
        raise KhepmjError(f"{path}: an .npy array, not an .npz file with the key 'genome'")
    with npz:
        if is_tree_file(npz.files):
            tree = load_tree(path)
            settings.update(arena=tree.arena or settings["arena"], model=tree.model or settings["model"])
            return tree, settings
        if "genome" not in npz.files:
            raise KhepmjError(f"{path} has no key 'genome' (keys: {', '.join(npz.files) or 'none'})")
        genome = npz["genome"]
    return check_genomes(genome)[0], settings


def _beside(arena, run_folder: Path):
    """The run's arena; one copied beside a moved run folder when the recorded path is gone."""
    if arena and not Path(arena).is_absolute() and not Path(arena).exists() and (run_folder / arena).exists():
        return str(run_folder / arena)
    return arena


def parse_start(text: str):
    """(None, a test start's index from 0) for a test start number, or ((x mm, y mm, heading rad), None)."""
    import numpy as np

    text = text.strip()
    if "," not in text:
        try:
            k = int(text)
        except ValueError:
            k = 0
        if not 1 <= k <= N_TEST_STARTS:
            raise KhepmjError(f"--start {text!r}: give a test start number 1..{N_TEST_STARTS} or X,Y,HEADING "
                              "(mm, mm, radians; e.g. 250,700,1.57 or 250,700,90deg)")
        return None, k - 1
    parts = [v.strip() for v in text.split(",")]
    degrees = len(parts) == 3 and parts[2].lower().endswith("deg")
    if degrees:
        parts[2] = parts[2][:-3]
    try:
        x, y, heading = (float(v) for v in parts)
    except ValueError:
        raise KhepmjError(f"--start {text!r}: give X,Y,HEADING as three numbers (mm, mm, radians; "
                          "e.g. 250,700,1.57 or 250,700,90deg)") from None
    if not np.isfinite([x, y, heading]).all():
        raise KhepmjError(f"--start {text!r}: x, y and heading must be finite numbers")
    return (x, y, float(np.radians(heading)) if degrees else heading), None


def view(argv=None) -> int:
    args = parse_args(argv)
    if args.steps is not None and args.steps < 1:
        raise KhepmjError(f"--steps {args.steps}: give 1 or more control steps")
    start, test_index = parse_start(args.start)
    robot, settings = load_controller(args.source)

    from khepmj.sim.simulator import BatchSimulator
    from khepmj.viz.viewer import Viewer, require_display
    from khepmj.world.world import World

    world = World(args.arena or settings["arena"], model=args.model or settings["model"] or "wheeled")
    if start is not None:
        world.check_start(start[0], start[1], what="--start")
    sim = BatchSimulator(world, threads=1, native=False,  # one robot, stepped here: no worker, no C loop
                         max_steps=_setting(settings, "max_steps", MAX_STEPS, int),
                         goal_radius_mm=_setting(settings, "goal_radius_mm", GOAL_RADIUS_MM, float),
                         noise=_setting(settings, "noise", True, bool),
                         occlusion=_setting(settings, "occlusion", False, bool))
    viewer = Viewer(robot, sim, seed=args.seed, start=test_index if start is None else start, speed=args.speed)
    require_display()  # once every input is checked
    episode = viewer.run(steps=args.steps)
    if args.steps is not None:
        job = episode.job
        print(json.dumps({"label": episode.label, "start": [float(job.x_mm[0]), float(job.y_mm[0]),
                                                            float(job.heading[0])],
                          "noise_seed": int(job.noise_seed[0]), "steps": episode.steps,
                          "pose": [float(v) for v in episode.pose], "over": episode.over,
                          "reached": episode.reached, "distance_mm": episode.distance_mm}))
    return 0


def _setting(settings: dict, key: str, default, kind):
    value = settings[key]
    if value is None:
        return default
    if kind is bool and not isinstance(value, bool):
        raise KhepmjError(f"config.yaml: evaluation.{key} {value!r} is not true or false")
    try:
        return kind(value)
    except (TypeError, ValueError):
        raise KhepmjError(f"config.yaml: evaluation.{key} {value!r} is not a number") from None


def main(argv=None) -> int:
    """`khepmj view`: exits 0 once the window is closed; a bad input or no display is one `error:` line and
    exit status 2 (common.run, which exits)."""
    return run(lambda: view(argv))


if __name__ == "__main__":
    main()
