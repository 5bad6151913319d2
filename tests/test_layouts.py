"""Several arenas in one run, and the generalisation test (issue 16): jobs grouped by world, the same
log with 1 and 2 cores and after a kill and resume, per-lamp and per-arena rates, bad input in one line."""

import csv
import json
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

from khepmj.evolution.patterns import PatternSpace
from khepmj.sim.controller import GENOME_LENGTH
from khepmj.sim.layouts import LayoutSimulator
from khepmj.sim.simulator import BatchSimulator, Jobs

ROOT = Path(__file__).resolve().parent.parent
COEVOLVE = [sys.executable, str(ROOT / "scripts" / "coevolve.py")]
EVALUATE = [sys.executable, str(ROOT / "scripts" / "evaluate.py")]
TWO = ["--method", "8", "--seed", "4", "--no-progress", "--arena", "paper", "--arena", "empty",
       "--set", "patterns.any_goal=true", "--set", "world.model=planar", "--set", "robots.population=8",
       "--set", "patterns.population=5", "--set", "evaluation.max_steps=100", "--set", "run.grid_png=false"]


def _log(path):
    with open(path / "log.csv") as f:
        return [{k: v for k, v in r.items() if k != "wall_seconds"} for r in csv.DictReader(f)]


def _run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, **kw)


@pytest.fixture(scope="module")
def two_arenas(tmp_path_factory):
    out = tmp_path_factory.mktemp("two") / "run"
    r = _run(COEVOLVE + TWO + ["--generations", "4", "--threads", "2", "--out", str(out)])
    assert r.returncode == 0, r.stderr
    return out


def test_jobs_of_two_arenas_are_each_arenas_own(rng):
    from khepmj.world.world import World

    worlds = [World("paper", model="planar"), World("empty", model="planar")]
    sims = [BatchSimulator(w, threads=1, max_steps=120) for w in worlds]
    genomes = rng.normal(0, 1, (5, GENOME_LENGTH))
    space = PatternSpace(worlds, any_goal=True)
    patterns = space.random(rng, 30)
    jobs = Jobs.make(np.arange(30) % 5, *patterns[:, :3].T, np.arange(30), **space.job_columns(patterns))
    out = LayoutSimulator(sims).evaluate(genomes, jobs)
    assert set(jobs.arena.tolist()) == {0, 1}
    for a in (0, 1):
        idx = np.nonzero(jobs.arena == a)[0]
        alone = jobs.take(idx)
        alone.arena = None
        want = sims[a].evaluate(genomes, alone)
        np.testing.assert_array_equal(out.final_distance_mm[idx], want.final_distance_mm)
        np.testing.assert_array_equal(out.steps[idx], want.steps)


def test_patterns_carry_lamp_and_arena_and_stay_free(rng):
    from khepmj.world.world import World

    worlds = [World("paper", model="planar"), World("maze", model="planar")]
    space = PatternSpace(worlds, any_goal=True)
    p = space.random(rng, 40)
    assert p.shape == (40, 6) and set(p[:, 5].tolist()) == {0.0, 1.0}
    moved = p + rng.normal(0, 300, p.shape) * np.array([1, 1, 1, 1, 1, 0])
    fixed = space.repair(moved)
    for row in fixed:
        w = worlds[int(row[5])]
        assert w.is_free(row[0], row[1]) and w.is_free(row[3], row[4])
    d = space.distances(fixed)
    same = fixed[:, 5][:, None] == fixed[:, 5][None, :]
    assert np.isinf(d[~same]).all() and np.isfinite(d[same]).all()
    # the distance is the larger of the starts' and the lamps'
    i, j = np.argwhere(same & ~np.eye(40, dtype=bool))[0]
    starts = np.hypot(*(fixed[i, :2] - fixed[j, :2]))
    lamps = np.hypot(*(fixed[i, 3:5] - fixed[j, 3:5]))
    assert d[i, j] == max(starts, lamps)


def test_two_arena_run_same_log_with_one_core(two_arenas, tmp_path):
    rows = _log(two_arenas)
    assert len(rows) == 4
    with open(two_arenas / "patterns.csv") as f:
        pats = list(csv.DictReader(f))
    assert {"lamp_x_mm", "lamp_y_mm", "arena"} <= set(pats[0]) and {p["arena"] for p in pats} == {"0", "1"}
    r = _run(COEVOLVE + TWO + ["--generations", "4", "--threads", "1", "--out", str(tmp_path / "one")])
    assert r.returncode == 0, r.stderr
    assert _log(tmp_path / "one") == rows


def test_two_arena_run_killed_and_resumed_matches(two_arenas, tmp_path):
    out = tmp_path / "killed"
    proc = subprocess.Popen(COEVOLVE + TWO + ["--generations", "4", "--out", str(out)], cwd=ROOT,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while time.time() < deadline and not (out / "checkpoint.npz").exists():
        time.sleep(0.05)
    time.sleep(random.Random(os.getpid()).uniform(0.0, 1.0))
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    r = _run(COEVOLVE + ["--resume", str(out), "--no-progress"])
    assert r.returncode == 0, r.stderr
    assert _log(out) == _log(two_arenas)


def test_evaluate_lamps_and_held_out_arenas(two_arenas, tmp_path):
    js = tmp_path / "g.json"
    r = _run(EVALUATE + [str(two_arenas), "--trials", "1", "--lamps", "3", "--arena", "corner", "--arena", "open",
                         "--json", str(js), "--png", str(tmp_path / "g.png")])
    assert r.returncode == 0, r.stderr
    res = json.loads(js.read_text())
    assert [a["arena"] for a in res["arenas"]] == ["corner.xml", "open.xml"] and res["lamps"] == 3
    for a in res["arenas"]:
        assert len(a["lamps"]) == 3
        rates = [lamp["success_rate"] for lamp in a["lamps"]]
        assert a["success_rate"] == pytest.approx(np.mean(rates))
        assert len({tuple(lamp["lamp_mm"]) for lamp in a["lamps"]}) == 3
        for lamp in a["lamps"]:  # the test starts keep the margin from the lamp in use
            pts = np.array(lamp["points"])
            assert np.hypot(*(pts[:, :2] - lamp["lamp_mm"]).T).min() >= 100.0
    assert res["success_rate"] == pytest.approx(np.mean([a["success_rate"] for a in res["arenas"]]))
    assert (tmp_path / "g-corner.png").stat().st_size > 0 and (tmp_path / "g-open.png").stat().st_size > 0


def test_lamp_positions_are_fixed_by_the_arena():
    from khepmj.sim.protocol import lamp_positions
    from khepmj.world.world import World

    world = World("paper", model="planar")
    a, b = lamp_positions(world, 10), lamp_positions(World("paper"), 10)
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(a[0], world.goal_mm)
    assert world.is_free(a[1:, 0], a[1:, 1]).all()
    gaps = np.hypot(*(a[:, None] - a[None]).transpose(2, 0, 1)) + np.eye(10) * 1e9
    assert gaps.min() > 150.0, "spread over the room"


@pytest.mark.parametrize("args,words", [
    (["--lamps", "0"], "--lamps 0"), (["--lamps", "-2"], "--lamps -2"),
    (["--arena", "paper", "--arena", "no-such-arena"], "no-such-arena"),
])
def test_evaluate_bad_input_is_one_line(two_arenas, args, words):
    assert words in one_line_error(_run(EVALUATE + [str(two_arenas), "--trials", "1"] + args))


def test_an_arena_list_with_one_that_fails_is_one_line(tmp_path):
    bad = tmp_path / "lamp-in-wall.xml"
    text = (ROOT / "arena" / "paper.xml").read_text()
    bad.write_text(text.replace('<site name="lamp" type="sphere" pos="0.83 0.78 0.03"',
                                '<site name="lamp" type="sphere" pos="0.8 0.55 0.03"'))  # inside room_south
    line = one_line_error(_run(COEVOLVE + TWO + ["--arena", str(bad), "--generations", "1",
                                                 "--out", str(tmp_path / "r")]))
    assert "arena 3 of 3" in line and "lamp-in-wall.xml" in line and "room_south" in line
    assert not (tmp_path / "r").exists(), "nothing written"
    line = one_line_error(_run(COEVOLVE + TWO + ["--arena", "nowhere", "--out", str(tmp_path / "s")]))
    assert "nowhere" in line


def test_two_arenas_on_ray_are_the_local_answer(rng, local_ray):
    from khepmj.backends.local import LocalBackend, SimulatorSettings
    from khepmj.backends.ray import RayBackend
    from khepmj.world.world import World

    settings = SimulatorSettings("paper", max_steps=80, model="planar", arenas=("paper", "empty"))
    worlds = [World("paper", model="planar"), World("empty", model="planar")]
    space = PatternSpace(worlds, any_goal=True)
    p = space.random(rng, 40)
    genomes = rng.normal(0, 1, (4, GENOME_LENGTH))
    jobs = Jobs.make(np.arange(40) % 4, *p[:, :3].T, np.arange(40), **space.job_columns(p))
    local = LocalBackend(settings, threads=1, world=worlds)
    want = local.evaluate(genomes, jobs)
    local.close()
    local_ray()
    with RayBackend(settings, num_actors=2) as backend:  # joins the session's Ray (this process holds it)
        got = backend.evaluate(genomes, jobs)
    np.testing.assert_array_equal(got.final_distance_mm, want.final_distance_mm)
    np.testing.assert_array_equal(got.steps, want.steps)


def test_a_run_on_two_arenas_draws_a_grid_for_each(tmp_path):
    out = tmp_path / "grids"
    assert TWO[-2:] == ["--set", "run.grid_png=false"]
    r = _run(COEVOLVE + TWO[:-2] + ["--set", "run.grid_trials=1", "--generations", "1", "--out", str(out)])
    assert r.returncode == 0, r.stderr
    assert (out / "grid.png").stat().st_size > 0 and (out / "grid-2-empty.png").stat().st_size > 0
    assert "on paper:" in r.stderr and "on empty:" in r.stderr
