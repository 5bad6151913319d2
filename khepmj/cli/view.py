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

from khepmj.cli.common import non_negative_int, positive_int
from khepmj.cli.common import parser as cli_parser
from khepmj.errors import KhepmjError
from khepmj.world.motion import ROBOT_MODEL_NAMES

N_TEST_STARTS = 100


def parse_args(argv=None) -> argparse.Namespace:
    from khepmj.viz.viewer import SPEEDS

    p = cli_parser("view", __doc__)
    p.add_argument("source", type=Path, help="a run folder holding best.npz, a controller .npz, or a tree.npz")
    p.add_argument("--arena", help="arena file or name (default: the run's, a tree's, else paper)")
    p.add_argument("--model", choices=ROBOT_MODEL_NAMES, help="robot model (default: the run's world.model, "
                   "a tree's, else wheeled)")
    p.add_argument("--start", default="1", help=f"the first episode: a test start number 1..{N_TEST_STARTS}, or "
                   "X,Y,HEADING in mm, mm and radians (0 = +x, counter-clockwise; end it with deg for "
                   "degrees, e.g. 250,700,90deg)")
    p.add_argument("--seed", type=non_negative_int, default=0,
                   help="noise seed of the test starts (as evaluate --seed: "
                   "test start K runs that test's trial 0 from point K)")
    p.add_argument("--speed", type=float, default=1.0, help=f"real-time factor (1: 100 control steps a second; "
                   f"the +/- keys step through {', '.join(f'{s:g}' for s in SPEEDS)})")
    p.add_argument("--steps", type=positive_int, help="for scripts and tests: after N control steps of the first "
                   "episode (or its end, if sooner) close the window and print the job and the pose as JSON")
    return p.parse_args(argv)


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


def main(argv=None) -> int:
    """`khepmj view`: 0 once the window is closed."""
    args = parse_args(argv)
    start, test_index = parse_start(args.start)
    from khepmj.evolution.loader import load_controller, test_config
    from khepmj.sim.from_config import settings_for
    from khepmj.viz.viewer import Viewer, require_display
    from khepmj.world.world import World

    loaded = load_controller(args.source)
    robot = loaded.controller
    cfg = test_config(loaded, [args.arena] if args.arena else None, args.model)
    world = World(cfg.arena, model=cfg.world.model)
    if start is not None:
        world.check_start(start[0], start[1], what="--start")
    # one robot, stepped here: no worker process, no C loop (the same answers, khepmj.sim.simulator)
    sim = settings_for(cfg, world.arena_path).build(1, world, native=False)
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
