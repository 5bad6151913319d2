"""Methods 9 and 10 (issue 13): competitive fitness sharing and a hall of fame, on small budgets."""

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
from recording import Recorder

from khepmj import config
from khepmj.errors import KhepmjError
from khepmj.evolution import hall_of_fame
from khepmj.evolution.coevolution import Evolution, State, _jobs, initial_state, shared_difficulty, sharing_counts
from khepmj.study.folder import evaluations_per_generation, parse_methods

ROOT = Path(__file__).resolve().parent.parent
COEVOLVE = [sys.executable, str(ROOT / "scripts" / "coevolve.py")]
# archive_min_distance_mm=0: every generation one pattern enters (nobody reaches the lamp in 20 steps)
SMALL = ["robots.population=6", "patterns.population=4", "evaluation.max_steps=20",
         "coevolution.archive_size=2", "coevolution.archive_sample=2", "coevolution.archive_min_distance_mm=0"]


def _evo(world, method, sets=SMALL):
    cfg, _ = config.load(method, overrides=list(sets))
    rec = Recorder(world, cfg.evaluation.max_steps)
    return cfg, Evolution(cfg, world, rec), rec


# --- evaluation counts -------------------------------------------------------------------
@pytest.mark.parametrize("method,base", [(9, 3 * 4 + 6 * 3 * 2), (10, 6 * 4 + 6 * 4 * 1)])
def test_evaluations_grow_with_the_archive_to_its_sample(empty_world, method, base):
    cfg, evo, _ = _evo(empty_world, method)
    state = initial_state(cfg, empty_world)
    counts, sizes = [], []
    for _ in range(4):
        state, gen = evo.step(state)
        counts.append(gen.row["evaluations"])
        sizes.append(gen.row["archive_size"])
    # generation 0 faces an empty archive, 1 a single entry, then the full sample of 2
    assert counts == [base, base + 6, base + 12, base + 12]
    assert sizes == [1, 2, 2, 2]
    assert evaluations_per_generation(cfg) == base + 12


def test_paper_sizes_count():
    counts = {m: evaluations_per_generation(config.load(m)[0]) for m in config.METHODS}
    assert counts == {1: 100, 2: 100, 3: 6000, 4: 6000, 5: 6000, 6: 660, 7: 660, 8: 660, 9: 960, 10: 6000,
                      11: 660, 12: 100}  # 11 and 12: methods 8 and 2 with CMA-ES robots, at their costs
    assert counts[10] <= counts[5], "the issue: method 10 no dearer than method 5"


def test_methods_1_to_8_keep_no_archive(empty_world):
    cfg, evo, rec = _evo(empty_world, 8, SMALL[:3])
    state, gen = evo.step(initial_state(cfg, empty_world))
    assert gen.row["archive_size"] == 0 and len(state.archive) == 0 and len(rec.calls) == 2


# --- competitive fitness sharing ---------------------------------------------------------
def test_a_pattern_that_alone_defeats_a_robot_earns_more_than_two_that_share_one():
    defeated = np.array([[1, 0, 0],    # robot 0: only pattern 0 defeats it
                         [0, 1, 1],    # robot 1: patterns 1 and 2 both do
                         [0, 0, 0]],   # robot 2 reaches the goal from all three
                        dtype=bool)
    np.testing.assert_allclose(hall_of_fame.competitive_share(defeated), [1.0, 0.5, 0.5])
    # everybody defeated by everybody: each pattern earns 1/3 per robot, a tie
    np.testing.assert_allclose(hall_of_fame.competitive_share(np.ones((2, 3), bool)), [2 / 3] * 3)


def test_defeat_is_not_reaching_and_unstable_jobs_defeat_nobody():
    reached = np.array([True, False, False])
    unstable = np.array([False, False, True])
    np.testing.assert_array_equal(hall_of_fame.defeats(reached, unstable), [False, True, False])


def test_lexicographic_ties_only_where_both_keys_tie():
    score = hall_of_fame.lexicographic(np.array([1.0, 0.5, 0.5, 0.5, 2.0]), np.array([0.0, 3.0, 1.0, 3.0, -5.0]))
    assert list(np.argsort(-score, kind="stable")) == [4, 0, 1, 3, 2]
    assert score[1] == score[3]


def test_method9_selects_patterns_by_competitive_share(empty_world):
    cfg, evo, rec = _evo(empty_world, 9)
    state = initial_state(cfg, empty_world)
    for _ in range(3):
        evaluated = state.patterns.copy()
        rec.calls.clear()
        state, _ = evo.step(state)
        genomes, _, out1 = rec.calls[0]
        defeated = hall_of_fame.defeats(out1.reached, out1.unstable).reshape(len(genomes), -1)
        tiebreak = shared_difficulty(out1.fitness.reshape(len(genomes), -1), sharing_counts(evaluated, 250),
                                     evo.f_max)
        score = hall_of_fame.lexicographic(hall_of_fame.competitive_share(defeated), tiebreak)
        top = evaluated[np.lexsort((np.arange(len(score)), -score))[:3]]
        robot0 = rec.calls[1][1].take(slice(0, 6, 2))  # robot 0's jobs: each judge twice
        np.testing.assert_array_equal(np.column_stack([robot0.x_mm, robot0.y_mm, robot0.heading]), top)


# --- the hall of fame ----------------------------------------------------------------
def _admit(archive, born, defeated, cands, fracs, g, leaves="oldest", size=3, min_mm=50.0, entries=1):
    return hall_of_fame.admit(archive, born, defeated, np.array(cands, float), np.array(fracs, float), g,
                              entries, size, min_mm, leaves)


def test_archive_grows_dedupes_and_the_oldest_leaves():
    a, b, d = np.zeros((0, 3)), np.zeros(0, np.int64), np.zeros(0)
    for g, x in enumerate((100, 300, 500)):
        a, b, d = _admit(a, b, d, [[x, 100, 0]], [1.0], g)
    assert a[:, 0].tolist() == [100, 300, 500] and b.tolist() == [0, 1, 2]
    # within 50 mm of an entry: the next candidate enters instead
    a, b, d = _admit(a, b, d, [[320, 100, 0], [700, 100, 0]], [1.0, 1.0], 3)
    assert a[:, 0].tolist() == [300, 500, 700], "full: the oldest (100) left"
    a2, _, _ = _admit(a, b, d, [[900, 100, 0], [900, 900, 0]], [1, 1], 4, entries=2)
    assert a2[:, 0].tolist() == [700, 900, 900]


def test_archive_solved_entries_leave_first():
    a = np.array([[100, 100, 0], [300, 100, 0], [500, 100, 0]], float)
    b, d = np.array([0, 1, 2]), np.array([0.9, 0.1, 0.1])
    a, b, d = _admit(a, b, d, [[700, 100, 0]], [1.0], 3, leaves="solved")
    assert a[:, 0].tolist() == [100, 500, 700], "the least defeating, oldest among equals, left"


def test_archive_measures_a_pattern_with_its_lamp_and_arena():
    """Any goal, several arenas: a start near an entry's start is a new problem when its lamp is far
    or its arena another (the sharing distance, khepmj.evolution.patterns), and the log's spread says so."""
    from khepmj.evolution.patterns import PatternSpace
    from khepmj.world.world import World

    space = PatternSpace([World("empty"), World("open")], any_goal=True)
    entry = np.array([[200, 200, 0, 800, 800, 0]], float)
    near = [[210, 200, 0, 810, 800, 0]]
    far_lamp, other_arena = [[210, 200, 0, 200, 800, 0]], [[210, 200, 0, 810, 800, 1]]
    one = (np.zeros(1, np.int64), np.ones(1))
    for cand, enters in ((near, False), (far_lamp, True), (other_arena, True)):
        a, _, _ = hall_of_fame.admit(entry, *one, np.array(cand, float), np.ones(1), 1, 1, 5, 50.0, "oldest",
                                     space.distances_to)
        assert len(a) == 1 + enters, cand
    a, _, _ = _admit(entry, *one, far_lamp, [1.0], 1)  # the default compares starts only
    assert len(a) == 1
    pats = np.array(entry.tolist() + far_lamp + other_arena, float)
    assert space.spread_mm(pats) == pytest.approx(600.0), "the one same-arena pair: lamps 600 mm apart"
    paper = PatternSpace(World("empty"))
    from khepmj.evolution.coevolution import spread_mm
    assert paper.spread_mm(pats[:, :3]) == spread_mm(pats[:, :3])


def test_archive_sample_is_reproducible_from_seed_and_generation():
    s = hall_of_fame.sample(20, 3, seed=7, generation=11)
    np.testing.assert_array_equal(s, hall_of_fame.sample(20, 3, seed=7, generation=11))
    assert len(set(s.tolist())) == 3 and s.min() >= 0 and s.max() < 20
    draws = {tuple(hall_of_fame.sample(20, 3, 7, g)) for g in range(10)}
    assert len(draws) > 5, "a new sample each generation"
    np.testing.assert_array_equal(hall_of_fame.sample(2, 3, 7, 11), [0, 1])


def test_archive_jobs_are_the_sample_with_their_own_noise_phase(empty_world):
    cfg, evo, rec = _evo(empty_world, 9, SMALL[:3] + ["coevolution.archive_size=5", "coevolution.archive_sample=2",
                                                      "coevolution.archive_min_distance_mm=0"])
    state = initial_state(cfg, empty_world)
    for g in range(5):
        before = state
        rec.calls.clear()
        state, gen = evo.step(state)
        assert gen.row["archive_size"] == min(g + 1, 5)
        if g == 0:
            assert len(rec.calls) == 2
            continue
        picked = hall_of_fame.sample(len(before.archive), 2, cfg.seed, g)
        want = _jobs(cfg, g, 3, np.arange(6), before.archive[picked], 1)
        for got, expected in zip(rec.calls[2][1].astuple(), want.astuple()):
            np.testing.assert_array_equal(got, expected)
        assert not set(want.noise_seed.tolist()) & set(rec.calls[1][1].noise_seed.tolist())
    assert (np.diff(state.archive_born) > 0).all(), "oldest first"


def test_an_older_checkpoint_loads_with_an_empty_archive(empty_world):
    cfg, _ = config.load(9, overrides=SMALL)
    arrays = initial_state(cfg, empty_world).arrays()
    for key in ("archive", "archive_born", "archive_defeated"):
        arrays.pop(key)
    state = State.from_arrays(arrays)
    assert state.archive.shape == (0, 3) and len(state.archive_born) == 0 and len(state.archive_defeated) == 0


# --- command line: reproducible, resumable, bad values refused ---------------------------------
TINY = ["--method", "9", "--seed", "2", "--no-progress", "--arena", "empty", "--set", "robots.population=10",
        "--set", "patterns.population=5", "--set", "evaluation.max_steps=60", "--set", "run.grid_png=false",
        "--set", "coevolution.archive_size=3", "--set", "coevolution.archive_sample=2"]


def _run(args, **kw):
    return subprocess.run(COEVOLVE + args, capture_output=True, text=True, cwd=ROOT, **kw)


def _log(path):
    with open(path / "log.csv") as f:
        return [{k: v for k, v in r.items() if k != "wall_seconds"} for r in csv.DictReader(f)]


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    out = tmp_path_factory.mktemp("m9") / "run"
    r = _run(TINY + ["--generations", "6", "--threads", "2", "--out", str(out)])
    assert r.returncode == 0, r.stderr
    return out


def test_method9_run_is_the_same_with_one_core_and_after_a_kill(reference, tmp_path):
    rows = _log(reference)
    assert [int(r["archive_size"]) for r in rows][-1] >= 1
    assert (reference / "patterns.png").stat().st_size > 0 and (reference / "evolution.png").stat().st_size > 0
    with np.load(reference / "checkpoint.npz", allow_pickle=False) as a:
        assert a["archive"].shape == (int(rows[-1]["archive_size"]), 3)
    r = _run(TINY + ["--generations", "6", "--threads", "1", "--out", str(tmp_path / "one")])
    assert r.returncode == 0, r.stderr
    assert _log(tmp_path / "one") == rows
    out = tmp_path / "killed"
    proc = subprocess.Popen(COEVOLVE + TINY + ["--generations", "6", "--out", str(out)], cwd=ROOT,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while time.time() < deadline and not (out / "checkpoint.npz").exists():
        time.sleep(0.02)
    time.sleep(random.Random(os.getpid()).uniform(0.0, 0.3))
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    r = _run(["--resume", str(out), "--no-progress"])
    assert r.returncode == 0, r.stderr
    assert _log(out) == rows
    # and a resume that surely starts mid-run: 3 generations, then on to 6 from the checkpoint
    short = tmp_path / "short"
    assert _run(TINY + ["--generations", "3", "--out", str(short)]).returncode == 0
    r = _run(["--resume", str(short), "--generations", "6", "--no-progress"])
    assert r.returncode == 0, r.stderr
    assert _log(short) == rows


@pytest.mark.parametrize("assignment,expected", [
    ("coevolution.pattern_sharing=pareto", "'coevolution.pattern_sharing' = 'pareto' is not one of distance, "
                                           "competitive"),
    ("coevolution.archive_size=-1", "'coevolution.archive_size' = -1 is out of range"),
    ("coevolution.archive_sample=0", "'coevolution.archive_sample' = 0 is out of range"),
    ("coevolution.archive_sample=30", "'coevolution.archive_sample' = 30 is larger than 'coevolution.archive_size'"),
    ("coevolution.archive_entries=0", "'coevolution.archive_entries' = 0 is out of range"),
    ("coevolution.archive_min_distance_mm=-5", "'coevolution.archive_min_distance_mm' = -5.0 is out of range"),
    ("coevolution.archive_leaves=newest", "'coevolution.archive_leaves' = 'newest' is not one of oldest, solved"),
    ("coevolution.sharing=false", "'coevolution.pattern_sharing: competitive' needs 'coevolution.sharing: true'"),
])
def test_bad_values_of_the_new_keys_are_refused(assignment, expected):
    with pytest.raises(KhepmjError) as exc:
        config.load(9, overrides=[assignment])
    assert expected in str(exc.value)


def test_an_archive_for_the_ga_is_refused():
    with pytest.raises(KhepmjError, match="'coevolution.archive_size' = 5 needs a co-evolution scheme"):
        config.load(2, overrides=["coevolution.archive_size=5"])


def test_bad_values_give_one_line_and_exit_2():
    for args, expected in ((["--method", "9", "--set", "coevolution.archive_leaves=newest"], "archive_leaves"),
                           (["--method", "10", "--set", "coevolution.archive_sample=21"], "archive_sample"),
                           (["--method", "13"], "unknown method 13 (accepted: 1 to 12")):
        r = _run(args)
        lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
        assert r.returncode == 2 and len(lines) == 1, r.stderr
        assert lines[0].startswith("error: ") and expected in lines[0], r.stderr


def test_studies_accept_methods_9_to_12():
    assert parse_methods("8-10") == [8, 9, 10]
    assert parse_methods("8-12") == [8, 9, 10, 11, 12]
    with pytest.raises(KhepmjError, match="no such value 13"):
        parse_methods("1-13")
