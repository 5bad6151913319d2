"""Videos and pictures of an evolved controller, rendered off-screen.

  khepmj render runs/NAME --out best.mp4            # 4 test starts, one after another
  khepmj render best.npz --out a.gif --starts 2 --size 320x320
  khepmj render runs/NAME --out a.mp4 --starts "250,700,0; 800,200,1.57"
  khepmj render runs/NAME --grid-png grid.png --trials 10

SOURCE is a run folder (best.npz, and config.yaml for the arena and max_steps), an
.npz file with the key `genome`, or a decision tree (tree.npz from khepmj explain: the
caption names the rule in force; arena and model are the tree's unless given). Headings
are in radians (0 = +x, counter-clockwise).
"""

import argparse

import numpy as np

from khepmj.cli.common import non_negative_int, positive_int, refuse_existing
from khepmj.cli.common import parser as cli_parser
from khepmj.errors import KhepmjError
from khepmj.evolution.loader import load_controller, test_config
from khepmj.sim.from_config import evaluator_for
from khepmj.viz import render
from khepmj.world.motion import ROBOT_MODEL_NAMES
from khepmj.world.world import World


def parse_args(argv=None) -> argparse.Namespace:
    p = cli_parser("render", __doc__)
    p.add_argument("source", help="a run folder holding best.npz, a controller .npz, or a tree.npz")
    p.add_argument("--out", help="video file: .mp4 (H.264) or .gif")
    p.add_argument("--grid-png", help="picture of the 100-start success test: .png")
    p.add_argument("--arena", help="arena file or name (default: the run's, else paper)")
    p.add_argument("--model", choices=ROBOT_MODEL_NAMES, help="robot model (default: the run's world.model)")
    p.add_argument("--starts", action="append",
                   help=f"a number N of spread test points, 1 to 100 (default {render.DEFAULT_STARTS}), or "
                        "x,y,heading triples in mm, mm, rad (x,y alone: heading 0); repeat or separate "
                        "with ';'")
    p.add_argument("--steps", type=positive_int,
                   help="control steps per run (default: the run's max_steps, else 2000)")
    p.add_argument("--size", default="{}x{}".format(*render.DEFAULT_SIZE), help="video frame WxH")
    p.add_argument("--fps", type=float, default=render.DEFAULT_FPS, help="video frames per second")
    p.add_argument("--every", type=positive_int, default=render.DEFAULT_EVERY,
                   help="one frame per K control steps (default %(default)s)")
    p.add_argument("--trials", type=positive_int, default=10, help="trials per start point for --grid-png")
    p.add_argument("--seed", type=non_negative_int, default=0, help="noise seed")
    p.add_argument("--no-progress", action="store_true", help="no progress bar or lines on stderr")
    p.add_argument("--force", action="store_true", help="replace an existing --out or --grid-png")
    return p.parse_args(argv)


def parse_size(text: str) -> tuple[int, int]:
    try:
        width, height = (int(v) for v in text.lower().split("x"))
    except ValueError:
        width = height = 0
    if width < 1 or height < 1:
        raise KhepmjError(f"--size {text!r}: give WIDTHxHEIGHT in pixels, e.g. 480x480")
    return width, height


def parse_starts(values: list[str] | None, world: World):
    """None (the default spread), a number of spread test points, or an (n, 3) array."""
    if not values:
        return None
    items = [s.strip() for v in values for s in v.split(";") if s.strip()]
    if len(items) == 1 and "," not in items[0]:
        n = int(items[0]) if items[0].isdigit() else 0
        if not 1 <= n <= len(render.test_points(world)):
            raise KhepmjError(f"--starts {items[0]!r}: give a number of test points, 1 to "
                              f"{len(render.test_points(world))}, or x,y,heading triples")
        return render.spread_starts(world, n)
    starts = []
    for item in items:
        try:
            numbers = [float(v) for v in item.split(",")]
        except ValueError:
            numbers = []
        if len(numbers) not in (2, 3):
            raise KhepmjError(f"--starts {item!r}: give x,y,heading (mm, mm, rad) or x,y")
        x, y, heading = (*numbers, 0.0)[:3]
        world.check_start(x, y, what=f"--starts {item!r}")
        starts.append((x, y, heading))
    return np.array(starts)


def main(argv=None) -> int:
    args = parse_args(argv)
    if not args.out and not args.grid_png:
        raise KhepmjError("nothing to do: give --out FILE.mp4|FILE.gif and/or --grid-png FILE.png")
    if not args.fps > 0 or args.fps == float("inf"):  # also NaN
        raise KhepmjError(f"--fps {args.fps:g}: give a number of video frames per second above 0")
    size = parse_size(args.size)
    refuse_existing([("--out", args.out), ("--grid-png", args.grid_png)], args.force)
    loaded = load_controller(args.source)
    genome = loaded.controller
    cfg = test_config(loaded, [args.arena] if args.arena else None, args.model)
    if args.steps is not None:
        cfg.evaluation.max_steps = args.steps
    world = World(cfg.arena, model=cfg.world.model)
    sim = evaluator_for(cfg, world)
    if args.out:
        starts = parse_starts(args.starts, world)
        frames = render.write_video(genome, world, args.out, starts=starts, size=size,
                                    fps=args.fps, every=args.every, seed=args.seed, simulator=sim,
                                    progress=not args.no_progress)
        print(f"wrote {args.out}: {frames} frames at {args.fps:g} fps")
    if args.grid_png:
        result = render.write_grid_png(genome, world, args.grid_png, trials=args.trials, seed=args.seed,
                                       simulator=sim, progress=not args.no_progress)
        print(f"wrote {args.grid_png}: success rate {100 * result['success_rate']:.1f} % "
              f"over {args.trials} trials")
    return 0
