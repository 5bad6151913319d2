"""research/env_steps.py: replaying a run counts its control steps, checks the log generation by generation,
and refuses a log the replay does not give."""

import csv
import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
RUN = ["--method", "2", "--seed", "4", "--no-progress", "--generations", "4", "--set", "robots.population=10",
       "--set", "evaluation.max_steps=150", "--set", "run.grid_png=false", "--arena", "empty"]


def script(name, *args):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    folder = "research" if (ROOT / "research" / name).is_file() else "scripts"  # coevolve.py is a user's script
    return subprocess.run([sys.executable, str(ROOT / folder / name), *args], capture_output=True, text=True,
                          env=env, cwd=ROOT, timeout=600)


def test_replay_counts_steps_and_checks_the_log(tmp_path):
    run = tmp_path / "run"
    made = script("coevolve.py", *RUN, "--out", str(run))
    assert made.returncode == 0, made.stderr
    rows = list(csv.DictReader((run / "log.csv").open()))
    res = script("env_steps.py", str(run), "--marks", "1k", "--trials", "1", "--json", str(tmp_path / "s.json"))
    assert res.returncode == 0, res.stderr
    out = json.loads((tmp_path / "s.json").read_text())
    evaluations = [int(r["evaluations"]) for r in rows]
    per_gen = [b - a for a, b in zip([0, *out["env_steps_per_generation_cumulative"]],
                                     out["env_steps_per_generation_cumulative"])]
    assert out["generations"] == out["generations_checked_against_log"] == 4
    # robots that miss the lamp run all 150 steps, those that reach it fewer
    for n, steps, row in zip(evaluations, per_gen, rows):
        assert n * (1 - float(row["reached_fraction"])) * 150 <= steps <= n * 150
    assert out["env_steps_total"] == sum(per_gen) and out["at_marks"][0]["generation"] == 0
    rows[2]["best_fitness"] = str(float(rows[2]["best_fitness"]) + 1.0)
    with (run / "log.csv").open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    bad = script("env_steps.py", str(run), "--marks", "1k", "--trials", "1")
    assert bad.returncode == 2 and "generation 2 replays" in bad.stderr and bad.stderr.count("\n") == 1
