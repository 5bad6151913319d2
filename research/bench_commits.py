#!/usr/bin/env python3
"""The evaluator's closed loop of other revisions against this tree's, in turns, in one run.

Each revision is exported with `git archive` into a temporary folder (the repository is
only read) and timed in its own process, taking turns with the others round after round,
so that the machine's load hits all alike; the figures are medians over rounds.

    python research/bench_commits.py a2b1a52 --rounds 5     # that commit against the working tree
    python research/bench_commits.py a2b1a52 --model planar  # the tree's planar model (old revisions: wheeled)
"""

import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from khepmj.cli.common import Parser, json_output, make_parent, refuse_existing, run

ROOT = Path(__file__).resolve().parent.parent

# runs inside the revision's tree: one timing of its BatchSimulator, printed as JSON
MEASURE = r"""
import json, os, sys, time
import numpy as np
from khepmj.sim.controller import GENOME_LENGTH
from khepmj.sim.simulator import BatchSimulator, Jobs
from khepmj.world.world import World
model, batch, steps, threads = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
world = World("paper") if model == "wheeled" else World("paper", model=model)
rng = np.random.default_rng(0)
pts = world.sample_free(rng, batch)
genomes = rng.normal(0, 1, (batch, GENOME_LENGTH))
jobs = Jobs.make(np.arange(batch), pts[:, 0], pts[:, 1], rng.uniform(-np.pi, np.pi, batch), np.arange(batch))
sim = BatchSimulator(world, threads=threads, max_steps=steps, goal_radius_mm=1e-9)
sim.evaluate(genomes, jobs.take(slice(0, 8)))  # build and load the native loop first
t, c = time.perf_counter(), time.process_time()
out = sim.evaluate(genomes, jobs)
n = int(out.steps.sum())
print(json.dumps({"wall": n / (time.perf_counter() - t), "cpu": n / (time.process_time() - c), "loop": sim.loop,
                  "checksum": float(out.final_distance_mm.sum())}))
"""


def export(rev: str, into: Path) -> Path:
    target = into / rev
    target.mkdir()
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", rev], capture_output=True, check=True).stdout
    subprocess.run(["tar", "-x", "-C", str(target)], input=archive, check=True)
    return target


def measure(tree: Path, args, threads: int) -> dict:
    env = dict(os.environ, PYTHONPATH=str(tree))
    done = subprocess.run([sys.executable, "-c", MEASURE, args.model, str(args.batch), str(args.steps), str(threads)],
                          cwd=tree, env=env, capture_output=True, text=True, check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def main() -> int:
    p = Parser(description=__doc__)
    p.add_argument("revisions", nargs="+", help="git revisions to time against the working tree")
    p.add_argument("--model", default="wheeled", choices=["wheeled", "planar"])
    p.add_argument("--batch", type=int, default=600)
    p.add_argument("--steps", type=int, default=300)
    p.add_argument("--rounds", type=int, default=5)
    p.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    json_output(p)
    args = p.parse_args()
    refuse_existing([("--json", args.json)], args.force)  # before the work, not after
    with tempfile.TemporaryDirectory() as tmp:
        trees = {rev: export(rev, Path(tmp)) for rev in args.revisions}
        trees["working tree"] = ROOT
        runs = {(name, t): [] for name in trees for t in args.threads}
        for _ in range(args.rounds):
            for t in args.threads:
                for name, tree in trees.items():
                    if args.model != "wheeled" and name != "working tree":
                        continue  # older revisions have only the wheeled model
                    runs[(name, t)].append(measure(tree, args, t))
    res = {}
    for (name, t), rows in runs.items():
        if rows:
            res[f"{name}, {t} thread(s)"] = {
                "wall_control_steps_per_s": statistics.median(r["wall"] for r in rows),
                "cpu_control_steps_per_s": statistics.median(r["cpu"] for r in rows),
                "checksum": rows[0]["checksum"], "loop": rows[0]["loop"]}
    for name, r in res.items():
        print(f"{name:32s} {r['wall_control_steps_per_s']:12,.0f} wall  {r['cpu_control_steps_per_s']:12,.0f} per CPU s"
              f"  ({r['loop']}, final distances sum {r['checksum']:.6f})")
    if args.json:
        make_parent(args.json).write_text(json.dumps(res, indent=1))
    return 0


if __name__ == "__main__":
    run(main)
