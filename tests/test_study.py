"""Studies: a grid of runs that resumes after SIGKILL, a report that regenerates and refuses mixed simulators."""

import csv
import itertools
import json
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from cli import one_line_error

from khepmj.sim.fingerprint import fingerprint
from khepmj.study import stats

ROOT = Path(__file__).resolve().parent.parent
STUDY = [sys.executable, str(ROOT / "scripts" / "study.py")]
TINY = ["--methods", "2,8", "--seeds", "0-1", "--arena", "empty", "--preset", "quick", "--generations", "3",
        "--set", "robots.population=8", "--set", "patterns.population=4", "--set", "evaluation.max_steps=150",
        "--test-trials", "1", "--no-progress"]


def _with(flag, value):
    """TINY with one flag's value replaced."""
    args = list(TINY)
    args[args.index(flag) + 1] = value
    return args


def _run(args, cwd=ROOT):
    return subprocess.run(STUDY + args, capture_output=True, text=True, cwd=cwd)


def _summary(path, drop=("wall_seconds",)):
    with open(path / "summary.csv") as f:
        return [{k: v for k, v in r.items() if k not in drop} for r in csv.DictReader(f)]


def _files(path):
    return {p.relative_to(path): p.read_bytes() for p in sorted(path.rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    out = tmp_path_factory.mktemp("study") / "tiny"
    r = _run(TINY + ["--threads", "2", "--out", str(out)])
    assert r.returncode == 0, r.stderr
    return out


def test_study_folder(study):
    for name in ("study.yaml", "summary.csv", "methods.csv", "claims.csv", "report.md", "success.png",
                 "fitness.png", "points.png"):
        assert (study / name).stat().st_size > 0, name
    rows = _summary(study, drop=())
    assert [(int(r["method"]), int(r["seed"])) for r in rows] == [(2, 0), (2, 1), (8, 0), (8, 1)]
    assert {r["generations"] for r in rows} == {"3"}
    assert [int(r["evaluations"]) for r in rows] == [3 * 8, 3 * 8, 3 * (3 * 4 + 8 * 3 * 2), 3 * (3 * 4 + 8 * 3 * 2)]
    assert all(0 <= float(r["success_rate"]) <= 1 and len(r["fingerprint"]) == 16 for r in rows)
    cell = json.loads((study / "m8-s1" / "cell.json").read_text())
    assert cell["fingerprint"] == rows[0]["fingerprint"] and cell["khepmj"]
    success = json.loads((study / "m8-s1" / "success.json").read_text())
    assert success["trials"] == 1 and len(success["per_point"]) == 100
    report = (study / "report.md").read_text()
    assert "not in our copy" in report and "| 2 GA, random start | 2 |" in report
    assert str(study.parent) not in report, "no absolute paths"
    # the cell's config records the repository's arena relative to the root: another checkout resumes it
    assert "arena: arena/empty.xml" in (study / "m2-s0" / "config.yaml").read_text()


def test_report_regenerates_byte_for_byte(study, tmp_path):
    copy = tmp_path / study.name  # the report's title is the folder's name
    shutil.copytree(study, copy)
    before = (copy / "report.md").read_bytes(), (copy / "summary.csv").read_bytes()
    for name in ("report.md", "summary.csv", "methods.csv"):
        (copy / name).unlink()
    r = _run(["--report", str(copy)])
    assert r.returncode == 0, r.stderr
    assert ((copy / "report.md").read_bytes(), (copy / "summary.csv").read_bytes()) == before


def test_killed_study_resumes_to_the_same_summary(study, tmp_path):
    out = tmp_path / "killed"
    proc = subprocess.Popen(STUDY + TINY + ["--out", str(out)], cwd=ROOT, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while time.time() < deadline and not (out / "m8-s0" / "checkpoint.npz").exists():  # a second cell, mid-run
        time.sleep(0.01)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    killed_in = [p.name for p in out.glob("m*-s*") if not (p / "success.json").exists()]
    assert killed_in, "the kill came after the cell had finished"
    r = _run(TINY + ["--out", str(out)])
    assert r.returncode == 0, r.stderr
    assert _summary(out) == _summary(study), f"killed with unfinished cells {killed_in}"
    # the same command once more: everything done, nothing rerun
    before = _files(out)
    r = _run(TINY + ["--out", str(out)])
    assert r.returncode == 0, r.stderr
    assert _files(out) == before


def test_mean_and_interval_from_the_cells(study):
    rates = [json.loads((study / f"m8-s{s}" / "success.json").read_text())["success_rate"] for s in (0, 1)]
    rng = np.random.default_rng(np.random.SeedSequence([stats.BOOTSTRAP_SEED, 8]))
    means = np.asarray(rates)[rng.integers(0, 2, size=(10_000, 2))].mean(axis=1)
    lo, hi = np.percentile(means, [2.5, 97.5])
    with open(study / "methods.csv") as f:
        row = [r for r in csv.DictReader(f) if r["method"] == "8"][0]
    assert float(row["mean_success"]) == pytest.approx(np.mean(rates), abs=1e-6)
    assert (float(row["ci_low"]), float(row["ci_high"])) == pytest.approx((lo, hi), abs=1e-6)
    line = [ln for ln in (study / "report.md").read_text().splitlines() if ln.startswith("| 8 ")][0]
    assert f"| {100 * np.mean(rates):.1f} [{100 * lo:.1f}, {100 * hi:.1f}] |" in line


def test_where_the_runs_fail_from_the_cells(study):
    tests = [json.loads((study / f"m8-s{s}" / "success.json").read_text()) for s in (0, 1)]
    shares = np.array([np.asarray(t["per_point"]) / t["trials"] for t in tests])
    mean = shares.mean(axis=0)
    line = [ln for ln in (study / "report.md").read_text().split("## Where the runs fail")[1].splitlines()
            if ln.startswith("| 8 |")][0]
    cells = [c.strip() for c in line.strip("|").split("|")]
    assert cells[1:5] == ["2", str(int((shares == 1).all(axis=0).sum())), str(int((shares == 0).all(axis=0).sum())),
                          str(int((mean < 0.5).sum()))]
    hardest = int(np.argmin(mean))
    x, y = tests[0]["points"][hardest][:2]
    assert cells[5].startswith(f"({x:.0f}, {y:.0f}): {100 * mean[hardest]:.0f} %"), cells[5]


def test_success_near_the_last_patterns_against_elsewhere():
    from khepmj.study.report import near_patterns_gap, others_mean

    points = np.array([[50.0, 50.0, 0.0], [150.0, 50.0, 0.0], [850.0, 850.0, 0.0], [950.0, 850.0, 0.0]])
    cell = {"points": points, "per_point": np.array([2.0, 4.0, 10.0, 8.0]), "test_trials": 10,
            "patterns": np.array([[60.0, 40.0, 1.0]])}  # within 100 mm of the first two starts only
    assert near_patterns_gap(cell) == pytest.approx((0.2 + 0.4) / 2 - (1.0 + 0.8) / 2)
    assert near_patterns_gap(dict(cell, patterns=np.zeros((0, 3)))) is None
    assert near_patterns_gap(dict(cell, patterns=np.array([[500.0, 500.0, 0.0]]))) is None, "none near"
    # with each start's difficulty taken out: the other runs' mean share from each start
    other = dict(cell, per_point=np.array([0.0, 2.0, 10.0, 10.0]))
    baseline = others_mean([cell, other], cell)
    assert baseline == pytest.approx([0.0, 0.2, 1.0, 1.0])
    assert near_patterns_gap(cell, baseline) == pytest.approx((0.2 + 0.2) / 2 - (0.0 - 0.2) / 2)


def test_mixed_fingerprints_refused(study, tmp_path):
    copy = tmp_path / "mixed"
    shutil.copytree(study, copy)
    cell = copy / "m8-s0" / "cell.json"
    data = json.loads(cell.read_text())
    data["fingerprint"] = "0123456789abcdef"
    cell.write_text(json.dumps(data))
    report = (copy / "report.md").read_bytes()
    line = one_line_error(_run(["--report", str(copy)]))
    assert "m8-s0" in line and "0123456789abcdef" in line and "m2-s0" in line
    assert (copy / "report.md").read_bytes() == report
    # and the runner will not add cells to it
    assert "m8-s0" in one_line_error(_run(TINY + ["--out", str(copy)]))


def test_bad_inputs(study, tmp_path):
    assert "--methods 1-13" in one_line_error(_run(["--methods", "1-13", "--out", str(tmp_path / "a")]))
    assert "--seeds 0-x" in one_line_error(_run(["--seeds", "0-x", "--out", str(tmp_path / "b")]))
    assert "per cell" in one_line_error(_run(TINY + ["--set", "seed=3", "--out", str(tmp_path / "c")]))
    before = _files(study)
    line = one_line_error(_run(TINY + ["--set", "robots.population=9", "--out", str(study)]))
    assert "robots.population" in line and "grows only" in line
    assert "arena" in one_line_error(_run(_with("--arena", "paper") + ["--out", str(study)]))
    no_lamp = tmp_path / "nolamp.xml"
    no_lamp.write_text((ROOT / "arena" / "empty.xml").read_text().replace('name="lamp"', 'name="sun"'))
    line = one_line_error(_run(_with("--arena", str(no_lamp)) + ["--out", str(tmp_path / "d")]))
    assert "no site named 'lamp'" in line
    other = tmp_path / "runs"
    other.mkdir()
    (other / "notes.txt").write_text("mine")
    assert "not a study" in one_line_error(_run(TINY + ["--out", str(other)]))
    assert "not a study" in one_line_error(_run(["--report", str(other)]))
    assert _files(study) == before, "nothing overwritten"
    assert (other / "notes.txt").read_text() == "mine" and len(list(other.iterdir())) == 1
    assert not any((tmp_path / n).exists() for n in "abcd")


def test_growth_and_a_cell_resumes_from_elsewhere(study, tmp_path):
    grown = tmp_path / "grown"
    shutil.copytree(study, grown)
    args = _with("--methods", "2")
    args[args.index("--seeds") + 1] = "0-2"
    r = _run(args + ["--out", str(grown)])
    assert r.returncode == 0, r.stderr
    rows = _summary(grown)
    assert [(r["method"], r["seed"]) for r in rows] == [("2", "0"), ("2", "1"), ("2", "2"), ("8", "0"), ("8", "1")]
    assert rows[:2] + rows[3:] == _summary(study)
    assert "seeds:\n- 0\n- 1\n- 2\n" in (grown / "study.yaml").read_text()
    # a cell is an ordinary run: coevolve.py --resume takes it, from any working directory
    r = subprocess.run([sys.executable, str(ROOT / "scripts" / "coevolve.py"), "--resume", str(grown / "m2-s2"),
                        "--no-progress"], capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 0, r.stderr


def test_fingerprint(empty_world, corner_world):
    one = fingerprint(empty_world, max_steps=150, threads=1)
    assert fingerprint(empty_world, max_steps=150, threads=2) == one
    assert fingerprint(empty_world, max_steps=150, threads=1, native=False) == one
    assert fingerprint(empty_world, max_steps=100, threads=2) != one
    assert fingerprint(empty_world, max_steps=150, goal_radius_mm=60.0, threads=2) != one
    assert fingerprint(corner_world, max_steps=150, threads=2) != one


def test_mann_whitney():
    x, y = [0.9, 0.8, 0.75, 0.7], [0.1, 0.2, 0.3]
    u, p, how = stats.mann_whitney_greater(x, y)
    assert (u, how) == (12.0, "exact") and p == pytest.approx(1 / 35)
    assert stats.mann_whitney_greater(y, x)[1] == pytest.approx(1.0)
    # with ties, small samples stay exact: every split of the pooled values, counted by brute force here
    a, b = [0.42, 0.477, 0.59, 0.16], [0.16, 0.16, 0.312]
    u, p, how = stats.mann_whitney_greater(a, b)
    both = np.array(a + b)
    splits = [np.array(c) for c in itertools.combinations(range(7), 4)]
    us = [sum((xi > yj) + 0.5 * (xi == yj) for xi in both[c] for yj in np.delete(both, c)) for c in splits]
    assert how == "exact, ties" and u == 10.0 and p == np.mean(np.array(us) >= u) == pytest.approx(4 / 35)
    # 3 runs that beat 3 tied ones: the best that 3 against 3 can show, 1/20, not the normal approximation's 0.038
    assert stats.mann_whitney_greater([0.42, 0.477, 0.59], [0.16, 0.16, 0.312])[1] == pytest.approx(1 / 20)
    scipy_stats = pytest.importorskip("scipy.stats")
    rng = np.random.default_rng(3)
    for tied, n in ((False, 10), (True, 13)):  # 13 + 13 tied: too many splits to count, the normal approximation
        a, b = rng.normal(0.5, 1, n - 1), rng.normal(0, 1, n)
        if tied:
            a, b = np.round(a), np.round(b)
        want = scipy_stats.mannwhitneyu(a, b, alternative="greater", method="asymptotic" if tied else "exact")
        assert stats.mann_whitney_greater(a, b)[1] == pytest.approx(want.pvalue, rel=1e-9)
    assert stats.mann_whitney_greater(a, b)[2] == "normal"


def test_holm_bonferroni_against_a_hand_computed_example():
    # m = 4 tests, alpha = 0.05; sorted, the p's are 0.005 (the 4th given), 0.01 (1st), 0.03 (3rd), 0.04 (2nd):
    #   rank 1: 0.005 < 0.05 / 4 = 0.0125  survives;  adjusted 4 x 0.005 = 0.02
    #   rank 2: 0.01  < 0.05 / 3 = 0.0167  survives;  adjusted max(0.02, 3 x 0.01 = 0.03) = 0.03
    #   rank 3: 0.03  < 0.05 / 2 = 0.025?  no: the procedure stops;  adjusted max(0.03, 2 x 0.03 = 0.06) = 0.06
    #   rank 4: 0.04 < 0.05 / 1 on its own, but it comes after the stop;  adjusted max(0.06, 1 x 0.04) = 0.06
    # (plain Bonferroni, 0.05 / 4 for each, would keep 0.005 alone)
    adjusted, survives = stats.holm([0.01, 0.04, 0.03, 0.005])
    assert adjusted == pytest.approx([0.03, 0.06, 0.06, 0.02])
    assert survives == [True, False, False, True]
    # adjusted p's are capped at 1; a family of one is the test alone; no family, nothing to correct
    assert stats.holm([0.6, 0.7]) == ([1.0, 1.0], [False, False])
    assert stats.holm([0.049]) == ([0.049], [True])
    assert stats.holm([]) == ([], [])


def test_a_studys_claims_are_corrected_together_on_the_p_their_verdict_names():
    from khepmj.study import report as study_report

    # method 3 above method 2 in every run: claim 1 (2 > 3) is refuted, with p = 1 / C(10, 5) = 1 / 252 for 3 > 2;
    # claim 2 (4 > 3) is not shown; the other claims have no runs on both sides, so the family is these two
    cells = _cells({2: [0.1, 0.2, 0.3, 0.4, 0.5], 3: [0.8, 0.85, 0.9, 0.95, 0.99], 4: [0.81, 0.86, 0.91, 0.93, 0.96]})
    claims = {r["claim"]: r for r in study_report.claim_rows(cells)}
    assert claims[1]["verdict"] == "refuted" and claims[1]["p_reverse"] == pytest.approx(1 / 252)
    assert claims[1]["holm_adjusted"] == pytest.approx(2 / 252) and claims[1]["holm_survives"] == "yes"
    assert claims[2]["verdict"].startswith("not shown") and claims[2]["holm_survives"] == ""
    # rank 2 of 2: its own p (the smaller one-sided one) times m - 2 + 1 = 1, no less than rank 1's
    smaller = min(claims[2]["p"], claims[2]["p_reverse"])
    assert smaller > 2 / 252 and claims[2]["holm_adjusted"] == pytest.approx(smaller)
    assert all(r["holm_adjusted"] is None and r["holm_survives"] == "" for k, r in claims.items() if k > 2)
    d = type("D", (), {"arena": "arena/paper.xml", "set": {}, "test_trials": 10, "methods": [2, 3, 4],
                       "seeds": [0, 1, 2, 3, 4], "preset": None, "generations": None, "test_seed": 0})()
    page = study_report.markdown("t", d, [], study_report.method_rows(cells), list(claims.values()), [])
    assert "Holm-Bonferroni: the 2 claims judged here" in page
    row1 = next(line for line in page.splitlines() if line.startswith("| 1 | method 3 is below"))
    assert row1.endswith("| refuted | 0.0040 (3 > 2), 0.0079, survives |")
    assert "Holm-Bonferroni: no claim has runs on both sides here" in study_report.markdown(
        "t", d, [], [], study_report.claim_rows(_cells({2: [0.5]})), [])


def test_a_study_simulates_the_robot_its_config_names(tmp_path):
    """world.model=planar: the cells, their test and the fingerprint all use the planar robot, not the default."""
    from khepmj.evolution.runs import RunDir
    from khepmj.sim.protocol import success_rate
    from khepmj.sim.simulator import BatchSimulator
    from khepmj.world.world import World

    out = tmp_path / "planar"
    args = _with("--methods", "2")
    args[args.index("--seeds") + 1] = "0"
    r = _run(args + ["--set", "world.model=planar", "--test-trials", "2", "--out", str(out)])
    assert r.returncode == 0, r.stderr
    planar, wheeled = World("empty", model="planar"), World("empty")
    cell = json.loads((out / "m2-s0" / "cell.json").read_text())
    assert cell["fingerprint"] == fingerprint(planar, max_steps=150)
    assert cell["fingerprint"] != fingerprint(wheeled, max_steps=150)
    genome = RunDir.open(out / "m2-s0").best_genome()
    recorded = json.loads((out / "m2-s0" / "success.json").read_text())["per_point"]
    # the recorded test is the planar robot's (150 steps as the study's cells had)
    with BatchSimulator(planar, max_steps=150) as sim:
        mine = success_rate(genome, planar, 2, 0, simulator=sim)["per_point"]
    assert recorded == mine


def test_a_cell_older_than_a_config_key_resumes(study, tmp_path):
    """A cell begun before a key existed (its config.yaml lacks it) resumes when the key's default is the study's."""
    import yaml

    old = tmp_path / "old"
    shutil.copytree(study, old)
    cell = old / "m8-s1"
    (cell / "success.json").unlink()
    data = yaml.safe_load((cell / "config.yaml").read_text())
    del data["arenas"], data["patterns"]["any_goal"]
    (cell / "config.yaml").write_text(yaml.safe_dump(data))
    r = _run(TINY + ["--out", str(old)])
    assert r.returncode == 0, r.stderr
    assert _summary(old) == _summary(study)
    # a key the cell has with another value than the study's is still refused
    (cell / "success.json").unlink()
    data["evaluation"]["max_steps"] = 160
    (cell / "config.yaml").write_text(yaml.safe_dump(data))
    assert "max_steps" in one_line_error(_run(TINY + ["--out", str(old)]))


def _cells(rates: dict) -> list:
    """Minimal finished cells (what claim_rows and method_rows read) from {method: [success rates]}."""
    evals = {5: 6000, 8: 660, 9: 960, 10: 6000}
    return [{"method": m, "seed": s, "success_rate": r, "wall_seconds": 1.0, "sharp_drops": 0,
             "nn_distance_mm": float("nan"), "evaluations_per_generation": evals.get(m, 100)}
            for m, rs in rates.items() for s, r in enumerate(rs)]


def test_methods_9_and_10_are_judged_against_method_8():
    from khepmj.study import report as study_report

    cells = _cells({8: [0.60, 0.62, 0.65, 0.58, 0.61], 9: [0.91, 0.95, 0.93, 0.97, 0.92], 10: [0.5, 0.7, 0.6]})
    claims = study_report.claim_rows(cells)
    beyond = {(r["first"], r["second"]): r for r in claims[len(study_report.CLAIMS):]}
    assert beyond[(9, 8)]["verdict"] == "confirmed" and beyond[(9, 8)]["p"] < 0.05
    assert beyond[(10, 8)]["verdict"] == "not shown at this number of runs"
    methods = study_report.method_rows(cells)
    d = type("D", (), {"arena": "arena/paper.xml", "set": {}, "test_trials": 10, "methods": [8, 9, 10],
                       "seeds": [0, 1, 2, 3, 4], "preset": None, "generations": None, "test_seed": 0})()
    page = study_report.markdown("t", d, [], methods, claims, [])
    section = page.split("## Beyond the paper")[1]
    row9 = next(line for line in section.splitlines() if line.startswith("| 9 | 5 | 93.6 ["))
    assert "| yes | yes |" in row9  # 9's mean and its whole interval meet the 90 % target
    row10 = next(line for line in section.splitlines() if line.startswith("| 10 | 3 | 60.0 ["))
    assert "| no | no |" in row10
    # the paper's mean against our interval, where the paper has one
    two = study_report.method_rows(_cells({2: [0.60, 0.65, 0.70], 5: [0.90, 0.92, 0.94], 9: [0.9, 0.8]}))
    table = study_report.markdown("t", d, [], two, study_report.claim_rows([]), []).split("## The paper's claims")[0]
    lines = {line.split(" ")[1]: line for line in table.splitlines() if line.startswith("| ") and "[" in line}
    assert lines["2"].endswith("| 64.9 | 79 | yes |") and lines["5"].endswith("| 68.5 | 87 | no |")
    assert lines["9"].endswith("| beyond the paper | beyond the paper | |")
    one = study_report.method_rows(_cells({5: [0.9]}))
    assert study_report.markdown("t", d, [], one, [], []).count("| 68.5 | 87 |  |") == 1  # one run: no interval
    # without methods 9 and 10 there is no such section
    plain = study_report.claim_rows(_cells({8: [0.6, 0.7]}))
    assert "Beyond the paper" not in study_report.markdown("t", d, [], study_report.method_rows(_cells({8: [0.6]})),
                                                          plain, [])


def test_detectable_difference_has_the_power_it_claims():
    rng = np.random.default_rng(7)
    for n1, n2 in ((10, 10), (10, 5)):
        x, y = rng.normal(60, 15, n1), rng.normal(50, 15, n2)
        d = stats.detectable_difference(x, y)
        sd = np.sqrt(((n1 - 1) * x.var(ddof=1) + (n2 - 1) * y.var(ddof=1)) / (n1 + n2 - 2))
        # fresh normal runs that differ by d, with that spread: the rank test finds it 4 times in 5
        hits = np.mean([stats.mann_whitney_greater(rng.normal(d, sd, n1), rng.normal(0, sd, n2))[1] < 0.05
                        for _ in range(2000)])
        assert 0.76 < hits < 0.84, (n1, n2, d, hits)
        # more runs detect less; the same runs give the same figure
        assert stats.detectable_difference(np.r_[x, x], np.r_[y, y]) < d == stats.detectable_difference(x, y)
    assert stats.detectable_difference([1.0, 2.0], [0.0, 1.0]) == np.inf  # 2 vs 2: p is never below 1/6
    from khepmj.study import report as study_report
    assert study_report._detectable(np.inf) == "none" and study_report._detectable(20.954) == "20.95"
    assert np.isnan(stats.detectable_difference([1.0], [0.0, 1.0]))
    assert np.isnan(stats.detectable_difference([3.0] * 4, [3.0] * 4))  # no spread: no estimate
