#!/usr/bin/env python3
"""One study process on two threads, or two single-threaded ones side by side? (docs/PERFORMANCE.md)

Times the paper's test of one best controller (10 trials x the 100 start points by default) once
on two threads, against the same episodes split over two single-threaded processes started
together, in turns, and prints each round and the median ratio. Pause anything else first.

    python research/bench_lanes.py studies/paper/m10-s0 --rounds 3
"""

import argparse
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from khepmj.cli.common import Parser, run  # noqa: E402


def lane(cell: str, threads: int, trials: int, start: float) -> float:
    """(child) Seconds for the test of the cell's best controller at `trials`, from `start` on."""
    import numpy as np

    from khepmj.sim.protocol import test_jobs
    from khepmj.sim.simulator import BatchSimulator
    from khepmj.world.world import World

    world = World("paper")
    sim = BatchSimulator(world, threads=threads)
    with np.load(Path(cell) / "best.npz", allow_pickle=False) as a:
        genome = a["genome"][None]
    sim.evaluate(genome, test_jobs(world, 1, 0, goal_radius_mm=sim.goal_radius_mm))  # builds the C loop
    jobs = test_jobs(world, trials, 0, goal_radius_mm=sim.goal_radius_mm)
    while time.time() < start:
        time.sleep(0.001)
    t = time.perf_counter()
    sim.evaluate(genome, jobs)
    return time.perf_counter() - t


def spawn(cell: str, threads: int, trials: int, start: float) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, __file__, cell, "--lane", str(threads), str(trials), str(start)],
                            stdout=subprocess.PIPE, text=True)


def main(argv=None):
    p = Parser(description=__doc__)
    p.add_argument("cell", help="a study cell (or run folder) with best.npz, on arena/paper.xml")
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--trials", type=int, default=10, help="trials in all (even: the two processes take half each)")
    p.add_argument("--lane", nargs=3, help=argparse.SUPPRESS)
    args = p.parse_args(argv)
    if args.lane:
        print(lane(args.cell, int(args.lane[0]), int(args.lane[1]), float(args.lane[2])))
        return 0
    ratios = []
    for r in range(args.rounds):
        one = spawn(args.cell, 2, args.trials, time.time() + 6)
        two_threads = float(one.communicate()[0])
        start = time.time() + 6
        pair = [spawn(args.cell, 1, args.trials // 2, start) for _ in range(2)]
        side_by_side = max(float(q.communicate()[0]) for q in pair)
        ratios.append(two_threads / side_by_side)
        print(f"round {r + 1}: two threads {two_threads:.2f} s, two processes side by side {side_by_side:.2f} s, "
              f"x {ratios[-1]:.3f}", flush=True)
    print(f"median ratio {statistics.median(ratios):.3f} (above 1: side by side is faster)")
    return 0


if __name__ == "__main__":
    run(main)
