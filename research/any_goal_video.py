#!/usr/bin/env python3
"""A video of a run's best controller reaching lamps in a layout: RUN ARENA OUT.gif (issue 16).

Three of the arena's ten test lamps (khepmj.sim.protocol.lamp_positions: 1, 4, 7), each from one of its
test starts, drawn where each run had its lamp."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import numpy as np  # noqa: E402

from khepmj.cli.common import run  # noqa: E402


def main(argv=None):
    from khepmj.errors import KhepmjError
    from khepmj.evolution.runs import RunDir
    from khepmj.sim.protocol import lamp_positions, test_points
    from khepmj.sim.simulator import BatchSimulator
    from khepmj.viz.render import write_video
    from khepmj.world.world import World

    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 3:
        raise KhepmjError("usage: any_goal_video.py RUN_FOLDER ARENA OUT.gif|OUT.mp4")
    rundir, arena, out = RunDir.open(argv[0]), argv[1], argv[2]
    model = (rundir.config().get("world") or {}).get("model", "wheeled")
    world = World(arena, model=model)
    lamps = lamp_positions(world, 10)[[1, 4, 7]]
    starts = np.array([test_points(world, goal_mm=lamp)[k] for lamp, k in zip(lamps, (12, 55, 91))])
    sim = BatchSimulator(world, max_steps=2000)
    n = write_video(rundir.best_genome(), world, out, starts=starts, goals=lamps, size=(180, 180), every=30,
                    fps=8, simulator=sim, hold_s=0.7)
    print(f"{n} frames -> {out}")
    return 0


if __name__ == "__main__":
    run(main)
