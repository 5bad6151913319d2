"""Run folders from the command line: reproducible, resumable after SIGKILL, bad input refused."""

import csv
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from cli import one_line_error

ROOT = Path(__file__).resolve().parent.parent
COEVOLVE = [sys.executable, str(ROOT / "scripts" / "coevolve.py")]
TINY = ["--method", "6", "--seed", "3", "--no-progress", "--set", "robots.population=12",
        "--set", "patterns.population=6", "--set", "evaluation.max_steps=120", "--set", "run.grid_png=false"]
# the same with CMA-ES robots (method 11, method 8's patterns): its state is rebuilt on resume by replaying ask/tell
TINY_CMA = ["--method", "11"] + TINY[2:]


def _log(path):
    with open(path / "log.csv") as f:
        rows = list(csv.DictReader(f))
    return [{k: v for k, v in r.items() if k != "wall_seconds"} for r in rows]


def _run(args, **kw):
    return subprocess.run(COEVOLVE + args, capture_output=True, text=True, cwd=ROOT, **kw)


def _reference(tmp_path_factory, name, args):
    out = tmp_path_factory.mktemp(name) / "run"
    r = _run(args + ["--generations", "5", "--threads", "2", "--out", str(out)])
    assert r.returncode == 0, r.stderr
    return out


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    return _reference(tmp_path_factory, "ref", TINY)


@pytest.fixture(scope="module")
def cma_reference(tmp_path_factory):
    return _reference(tmp_path_factory, "ref-cma", TINY_CMA)


# the GA's run and CMA-ES's: a test of either takes its run and the arguments that made it
OPTIMIZERS = pytest.mark.parametrize("ref,args", [("reference", TINY), ("cma_reference", TINY_CMA)], ids=["ga", "cma"])


def test_run_folder_contents(reference):
    for name in ("config.yaml", "log.csv", "patterns.csv", "best.npz", "checkpoint.npz",
                 "evolution.png", "patterns.png"):
        assert (reference / name).stat().st_size > 0, name
    rows = _log(reference)
    assert [int(r["generation"]) for r in rows] == list(range(5))
    assert all(int(r["evaluations"]) == 3 * 6 + 12 * 3 * 2 for r in rows)
    with np.load(reference / "checkpoint.npz", allow_pickle=False) as a:
        assert int(a["generation"]) == 5 and a["robots"].shape == (12, 323)
    with np.load(reference / "best.npz", allow_pickle=False) as a:
        assert a["genome"].shape == (323,)


@OPTIMIZERS
def test_same_seed_same_log_with_one_thread(ref, args, request, tmp_path):
    """One simulator thread and one BLAS thread (OpenBLAS takes every core unless told): the log of two of each."""
    reference = request.getfixturevalue(ref)
    r = _run(args + ["--generations", "5", "--threads", "1", "--out", str(tmp_path / "one")],
             env=os.environ | {"OPENBLAS_NUM_THREADS": "1"})
    assert r.returncode == 0, r.stderr
    assert _log(tmp_path / "one") == _log(reference)


@OPTIMIZERS
def test_killed_and_resumed_run_matches(ref, args, request, tmp_path):
    reference = request.getfixturevalue(ref)
    out = tmp_path / "killed"
    proc = subprocess.Popen(COEVOLVE + args + ["--generations", "5", "--out", str(out)], cwd=ROOT,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while time.time() < deadline and not (out / "checkpoint.npz").exists():
        time.sleep(0.05)
    time.sleep(random.Random(os.getpid()).uniform(0.0, 1.5))
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    r = _run(["--resume", str(out), "--no-progress"])
    assert r.returncode == 0, r.stderr
    assert _log(out) == _log(reference)


def test_bad_inputs(reference, tmp_path):
    assert "unknown method 13" in one_line_error(_run(["--method", "13"]))
    # argparse's own mistakes too: one line, not the usage first
    assert "argument --method: invalid int value: 'x' (see khepmj evolve --help)" in one_line_error(
        _run(["--method", "x"]))
    assert "unrecognized arguments: --bogus" in one_line_error(_run(["--bogus"]))
    assert "did you mean 'robots.population'" in one_line_error(_run(["--set", "robots.populaton=5"]))
    assert "out of range" in one_line_error(_run(["--set", "robots.population=0"]))
    assert "out of range" in one_line_error(_run(["--set", "robots.crossover_rate=1.5"]))
    assert "must be an integer" in one_line_error(_run(["--set", "generations=many"]))
    bad = tmp_path / "bad.yaml"
    bad.write_text("robots: [1,\n")
    assert f"config file {bad} line 2: malformed YAML" in one_line_error(_run(["--config", str(bad)]))
    bad.write_bytes(b"robots:\n  population: \xff\n")  # not UTF-8 text
    assert f"config file {bad}: cannot be read" in one_line_error(_run(["--config", str(bad)]))
    bad.write_text("generations: abc\n")  # named even though the preset replaces it
    assert f"{bad}: 'generations' must be an integer" in one_line_error(
        _run(["--config", str(bad), "--preset", "quick", "--out", str(tmp_path / "z")]))
    assert not (tmp_path / "z").exists()
    bad.write_text("- robots\n- seed")
    assert "must be a YAML mapping of keys to values, not a list" in one_line_error(_run(["--config", str(bad)]))
    no_lamp = tmp_path / "nolamp.xml"
    no_lamp.write_text((ROOT / "arena" / "empty.xml").read_text().replace('name="lamp"', 'name="sun"'))
    assert "no site named 'lamp'" in one_line_error(_run(["--arena", str(no_lamp), "--out", str(tmp_path / "x")]))
    assert "overlaps" in one_line_error(_run(["--method", "1", "--arena", "corner",
                                              "--set", "coevolution.fixed_start=[700,250,0]",
                                              "--set", "robots.population=4", "--out", str(tmp_path / "y")]))
    before = (reference / "log.csv").read_text()
    assert "already exists" in one_line_error(_run(TINY + ["--out", str(reference)]))
    assert "config differs" in one_line_error(_run(["--resume", str(reference), "--seed", "4"]))
    assert "not a run folder" in one_line_error(_run(["--resume", str(tmp_path)]))
    assert (reference / "log.csv").read_text() == before, "nothing overwritten"


def test_evaluate_script(reference, tmp_path):
    out = tmp_path / "rate.json"
    r = subprocess.run([sys.executable, str(ROOT / "scripts" / "evaluate.py"), str(reference), "--trials", "1",
                        "--json", str(out)], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    import json

    res = json.loads(out.read_text())
    assert 0 <= res["success_rate"] <= 1 and len(res["per_point"]) == 100
    assert "success_rate" in r.stdout


def test_evaluate_json_says_what_was_tested(reference, tmp_path):
    """Beside the rates, the JSON holds the source, arena, robot model, trials, lamps, noise seed, evaluation
    settings, versions and the simulator's fingerprint, as a study cell records it (fingerprint.of_run)."""
    import json

    import mujoco

    import khepmj
    from khepmj import config
    from khepmj.evolution.runs import RunDir
    from khepmj.sim.fingerprint import of_run
    from khepmj.world.world import World

    evaluate = [sys.executable, str(ROOT / "scripts" / "evaluate.py"), str(reference), "--trials", "1", "--seed", "5",
                "--no-progress", "--json"]
    r = subprocess.run(evaluate + [str(tmp_path / "one.json")], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    res = json.loads((tmp_path / "one.json").read_text())
    assert list(res)[:5] == ["success_rate", "per_trial", "per_point", "points", "trials"]  # today's, first
    cfg = config.build(RunDir(reference).config(), "config.yaml")
    world = World(cfg.arena, model=cfg.world.model)
    assert res["fingerprint"] == of_run(world, cfg)
    assert (res["source"], res["controller"], res["model"], res["trials"], res["noise_seed"]) == (
        str(reference), "mlp", "wheeled", 1, 5)
    assert (res["arena"], res["arena_file"], res["lamps"]) == ("paper.xml", str(world.arena_path), 1)
    assert res["lamp_mm"] == world.goal_mm.tolist()
    assert res["evaluation"] == {"max_steps": 120, "goal_radius_mm": 50.0, "noise": True, "occlusion": False}
    assert (res["khepmj"], res["mujoco"]) == (khepmj.__version__, mujoco.__version__)
    assert res["loop"] in ("native", "numpy")
    assert "git_commit" in res
    r = subprocess.run(evaluate + [str(tmp_path / "two.json"), "--arena", "paper", "--arena", "empty"],
                       capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    res = json.loads((tmp_path / "two.json").read_text())
    assert list(res)[:4] == ["success_rate", "trials", "lamps", "arenas"]
    assert {"source", "controller", "model", "noise_seed", "evaluation", "khepmj", "mujoco", "loop"} <= set(res)
    assert [a["arena"] for a in res["arenas"]] == ["paper.xml", "empty.xml"]
    assert res["arenas"][0]["fingerprint"] == of_run(world, cfg) != res["arenas"][1]["fingerprint"]
    assert res["arenas"][1]["arena_file"] == str(World("empty").arena_path)
    # a --json or --png that exists is kept, the run refused in one line; --force replaces it
    kept = (tmp_path / "one.json").read_text()
    png = tmp_path / "g-empty.png"  # the second arena's picture of --png g.png
    png.write_bytes(b"mine")
    again = evaluate + [str(tmp_path / "one.json")]
    assert "--json" in one_line_error(subprocess.run(again, capture_output=True, text=True, cwd=ROOT))
    both = evaluate + [str(tmp_path / "new.json"), "--arena", "paper", "--arena", "empty",
                       "--png", str(tmp_path / "g.png")]
    refused = subprocess.run(both, capture_output=True, text=True, cwd=ROOT)
    assert f"--png {png}: exists; pass --force" in one_line_error(refused)
    assert (tmp_path / "one.json").read_text() == kept and png.read_bytes() == b"mine"
    assert not (tmp_path / "new.json").exists() and not (tmp_path / "g-paper.png").exists(), "nothing written"
    r = subprocess.run(again + ["--force"], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr


@OPTIMIZERS
def test_a_run_made_with_set_extends_with_generations(ref, args, request, tmp_path):
    """--resume DIR --generations N keeps the run's own --set values (it used to re-read the method file)."""
    reference = request.getfixturevalue(ref)
    out = tmp_path / "short"
    assert _run(args + ["--generations", "3", "--out", str(out)]).returncode == 0
    r = _run(["--resume", str(out), "--generations", "5", "--no-progress"])
    assert r.returncode == 0, r.stderr
    assert _log(out) == _log(reference)


def test_not_on_a_terminal_progress_is_a_line_per_generation(tmp_path):
    """A log or a pipe (`make demo | tee`) sees each generation: number, best, mean, reached, seconds."""
    args = [a for a in TINY if a != "--no-progress"]
    r = _run(args + ["--generations", "2", "--out", str(tmp_path / "run")])
    assert r.returncode == 0, r.stderr
    lines = [line for line in r.stderr.splitlines() if line.startswith("generation ")]
    assert [line.split(":")[0] for line in lines] == ["generation 1/2", "generation 2/2"]
    assert all("best " in line and "mean " in line and "reached " in line and line.endswith(" s") for line in lines)
    assert f"{tmp_path / 'run' / 'evolution.png'}:" in r.stderr, "where to look"


def test_the_demo_preset_learns_at_a_reduced_size(tmp_path):
    """`make demo`'s preset (method 2, planar robot, a video at the end), made small: it learns."""
    out = tmp_path / "demo"
    r = _run(["--method", "2", "--preset", "demo", "--arena", "empty", "--generations", "12", "--out", str(out),
              "--set", "robots.population=30", "--set", "evaluation.max_steps=500", "--set", "run.video_size=64",
              "--set", "run.video_starts=2", "--set", "run.video_every=25", "--set", "run.grid_trials=1"])
    assert r.returncode == 0, r.stderr
    assert r.stderr.startswith("demo: method 2 at the paper's sizes"), r.stderr.splitlines()[0]
    rows = _log(out)
    assert float(rows[-1]["best_fitness"]) > float(rows[0]["best_fitness"])
    assert float(rows[-1]["reached_fraction"]) > 0
    assert (out / "best.mp4").stat().st_size > 0 and f"{out / 'best.mp4'}:" in r.stderr
    assert "on the wheeled robot the studies use: khepmj evolve --method 2" in r.stderr


def test_a_quick_run_names_the_full_size_command(tmp_path):
    r = _run(["--method", "1", "--preset", "quick", "--generations", "1", "--no-progress", "--set",
              "robots.population=4", "--set", "evaluation.max_steps=50", "--set", "run.grid_png=false",
              "--out", str(tmp_path / "q")])
    assert r.returncode == 0, r.stderr
    assert r.stderr.rstrip().endswith("the paper's full-size run: khepmj evolve --method 1"), r.stderr[-300:]


def test_a_log_with_a_hole_is_not_resumed(reference, tmp_path):
    """log.csv put back to an older copy (a checkout) while checkpoint.npz went on: resuming would
    leave generations missing from the log, so it is refused, naming the file, and nothing changes."""
    import shutil

    out = tmp_path / "hole"
    shutil.copytree(reference, out)
    lines = (out / "log.csv").read_text().splitlines(keepends=True)
    (out / "log.csv").write_text(lines[0] + "".join(lines[3:]))
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    r = _run(["--resume", str(out), "--generations", "6", "--no-progress"])
    assert "log.csv: holds 3 of the 5 generations" in one_line_error(r)
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
