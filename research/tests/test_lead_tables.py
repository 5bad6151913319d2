"""docs/REPRODUCTION.md's lead tables: written from the studies' methods.csv and claims.csv, the rest of the
page untouched."""

import subprocess
import sys
from pathlib import Path

import pytest
from lead_tables import END, rewrite

from khepmj.errors import KhepmjError

ROOT = Path(__file__).resolve().parents[2]
HEADER = "method,runs,mean_success,ci_low,ci_high,best,worst,mean_wall_seconds,evaluations_per_generation\n"


def _study(root: Path, rows: str, name: str = "s", arena: str = "arena/paper.xml") -> None:
    (root / "studies" / name).mkdir(parents=True)
    (root / "studies" / name / "methods.csv").write_text(HEADER + rows)
    (root / "studies" / name / "study.yaml").write_text(f"methods: [1, 2]\nseeds: [0]\narena: {arena}\n")


def test_a_lead_table_is_rewritten_and_nothing_else(tmp_path):
    _study(tmp_path, "2,10,0.668700,0.589398,0.761003,0.9460,0.4830,47.84,100\n"
                     "5,1,0.815000,0.815000,0.815000,0.8150,0.8150,4252.25,6000\n"
                     "9,3,0.5,0.4,0.6,0.7,0.3,1.0,960\n")
    page = tmp_path / "page.md"
    page.write_text(f"before\n<!-- lead table: studies/s -->\n| stale |\n{END}\nafter\n")
    assert rewrite(page, tmp_path)
    assert page.read_text().split("\n") == [
        "before", "<!-- lead table: studies/s -->",
        "| method | runs | mean success % [95 % CI] | best, worst % | paper: mean (best) % |", "|---|---|---|---|---|",
        "| 2 GA, random start | 10 | 66.9 [58.9, 76.1] | 94.6, 48.3 "
        "| 64.9 (79): the layout was chosen on methods 1 and 2 |",
        "| 5 4 + inter-generation fitness | 1 | 81.5 |  | 68.5 (87) |",  # one run: no interval, no spread
        "| 9 8, competitive sharing + hall of fame | 3 | 50.0 [40.0, 60.0] | 70.0, 30.0 | beyond the paper |",
        END, "after", ""]
    assert not rewrite(page, tmp_path)  # up to date: unchanged


def test_only_the_calibrated_layout_marks_methods_1_and_2_as_no_test(tmp_path):
    """arena/paper.xml was chosen for methods 1 and 2 to land near Table 1; on another layout they are a test."""
    row = "2,10,0.668700,0.589398,0.761003,0.9460,0.4830,47.84,100\n"
    _study(tmp_path, row, "paper", "paper")  # the default layout, named as a run would name it
    _study(tmp_path, row, "open", "arena/open.xml")
    page = tmp_path / "page.md"
    page.write_text(f"<!-- lead table: studies/paper -->\n{END}\n<!-- lead table: studies/open -->\n{END}\n")
    rewrite(page, tmp_path)
    rows = [line for line in page.read_text().split("\n") if line.startswith("| 2 ")]
    assert rows[0].endswith("| 64.9 (79): the layout was chosen on methods 1 and 2 |")
    assert rows[1].endswith("| 64.9 (79) |")


CLAIMS_HEADER = ("claim,measure,first,second,sense,runs,effect,ci_low,ci_high,p_one_sided,p_reverse,"
                 "detectable_at_80_power,verdict,holm_adjusted_p,holm_survives\n")
CLAIMS_ROWS = ("1,success,2,3,>,10 / 5,-14.6000,-26.0000,-2.9000,0.9800,0.0280,21.0000,refuted,0.0840,no\n"
               "2,success,4,3,>,0 / 5,,,,,,,not run,,\n"
               "7,sharp_drops,7,8,>,10 / 10,3.2000,-1.1000,8.9000,0.2910,0.7200,,not shown at this number of runs,"
               "0.5820,\n"
               "12,nn_distance_mm,7,6,>,10 / 10,9.5300,-2.7000,21.2000,0.0530,0.9500,19.0000,"
               "not shown at this number of runs,0.1060,\n")


def test_a_lead_claims_table_shows_the_judged_claims_only(tmp_path):
    _study(tmp_path, "")
    (tmp_path / "studies/s/claims.csv").write_text(CLAIMS_HEADER + CLAIMS_ROWS)
    page = tmp_path / "page.md"
    page.write_text(f"<!-- lead claims: studies/s -->\n{END}\n")
    assert rewrite(page, tmp_path)
    assert page.read_text().split("\n")[1:-2] == [
        "| # | claim | runs | effect [95 % CI] | p (one-sided) | verdict | Holm (m = 3): adjusted p |",
        "|---|---|---|---|---|---|---|",
        "| 1 | method 3 is below method 2 (co-evolution alone does not beat the GA with random starts): 2 > 3 "
        "| 10 / 5 | -14.6 points [-26.0, -2.9] | 0.980 | refuted | 0.084, does not survive |",
        "| 7 | inter-generation fitness stabilises the run: fewer sharp drops (modified): 7 > 8 | 10 / 10 "
        "| +3.20 sharp drops a run [-1.10, +8.90] | 0.291 | not shown at this number of runs | 0.582 |",
        "| 12 | fitness sharing spreads the patterns (modified): 7 > 6 | 10 / 10 | +9.5 mm [-2.7, +21.2] | 0.053 "
        "| not shown at this number of runs | 0.106 |"]


def test_the_layouts_table_sets_the_claims_side_by_side_and_names_the_robust_ones(tmp_path):
    """A claim is robust only with one verdict, confirmed or refuted, on every layout; a study not there yet
    leaves its column "not run", and the page is written again as it arrives."""
    header = CLAIMS_HEADER
    refuted_1 = "1,success,2,3,>,10 / 10,-19.6400,-29.2603,-9.0795,0.9974,0.0034,14.9552,refuted,0.0479,yes\n"
    not_shown_12 = ("12,nn_distance_mm,7,6,>,10 / 10,9.4854,-2.6838,21.2042,0.0526,0.9554,17.5337,"
                    "not shown at this number of runs,0.6307,\n")
    confirmed_12 = "12,nn_distance_mm,7,6,>,10 / 10,16.3,5.8,27.1,0.0093,0.9920,9.0,confirmed,0.0558,no\n"
    for name, rows in (("a", refuted_1 + not_shown_12), ("b", refuted_1.replace("0.0479,yes", "0.0900,no")
                                                              + confirmed_12)):
        _study(tmp_path, "", name)
        (tmp_path / f"studies/{name}/claims.csv").write_text(header + rows)
    page = tmp_path / "page.md"
    page.write_text(f"<!-- lead layouts: studies/a studies/b studies/c -->\n{END}\n")
    assert rewrite(page, tmp_path)
    lines = page.read_text().split("\n")
    assert lines[1] == ("| # | claim (1-12: the paper's, in its words; 13-17: beyond it) | a (`studies/a`) "
                        "| b (`studies/b`) | c (`studies/c`) | on all 3 layouts |")
    assert len([line for line in lines if line.startswith("| ") and line[2].isdigit()]) == 17  # every claim
    row1 = next(line for line in lines if line.startswith("| 1 |"))
    assert row1 == ("| 1 | method 3 is below method 2 (co-evolution alone does not beat the GA with random starts): "
                    "2 > 3 (points) | -19.6 [-29.3, -9.1], p 0.0034 (3 > 2), refuted; Holm 0.048, survives "
                    "| -19.6 [-29.3, -9.1], p 0.0034 (3 > 2), refuted; Holm 0.090, does not survive | not run "
                    "| no: not run on c |")
    assert lines[-3] == ("Robust (one verdict, confirmed or refuted, on all 3 layouts): none. "
                         "Judged on all 3: 0 of the 17 claims.")
    # the third layout arrives: claim 1 holds the same way on all three, claim 12 does not
    _study(tmp_path, "", "c")
    (tmp_path / "studies/c/claims.csv").write_text(header + refuted_1 + not_shown_12)
    assert rewrite(page, tmp_path)
    lines = page.read_text().split("\n")
    assert next(line for line in lines if line.startswith("| 1 |")).endswith("| **robust**: refuted on all 3 |")
    row12 = next(line for line in lines if line.startswith("| 12 |"))
    assert "| +16.3 [+5.8, +27.1], p 0.0093 (7 > 6), confirmed; Holm 0.056, does not survive |" in row12
    assert "| +9.5 [-2.7, +21.2], p 0.053 (7 > 6), not shown; Holm 0.631 |" in row12
    assert row12.endswith("| no: the verdicts differ |")
    assert next(line for line in lines if line.startswith("| 2 |")).endswith("| no: not run on a, b, c |")
    assert lines[-3] == ("Robust (one verdict, confirmed or refuted, on all 3 layouts): 1 (refuted). "
                         "Judged on all 3: 2 of the 17 claims.")
    assert not rewrite(page, tmp_path)
    # a claims.csv from before the Holm columns, or a study folder without its report, is one clear error
    (tmp_path / "studies/c/claims.csv").write_text(header.replace(",holm_adjusted_p,holm_survives", "")
                                                   + refuted_1.replace(",0.0479,yes", ""))
    with pytest.raises(KhepmjError, match="no p_reverse/holm_adjusted_p/holm_survives columns"):
        rewrite(page, tmp_path)
    (tmp_path / "studies/c/claims.csv").unlink()
    with pytest.raises(KhepmjError, match="studies/c/claims.csv does not exist"):
        rewrite(page, tmp_path)


def test_the_cost_table_sums_the_cells_wall_times(tmp_path):
    head = "method,seed,success_rate,wall_seconds\n"
    for name, rows in (("studies/a", "1,0,0.5,3600\n1,1,0.5,1800\n"), ("studies/cal/x", "2,0,0.1,360\n"),
                       ("studies/cal/y", "2,0,0.1,720\n2,1,0.2,0\n")):
        (tmp_path / name).mkdir(parents=True)
        (tmp_path / name / "summary.csv").write_text(head + rows)
    (tmp_path / "studies/a/m1-s0").mkdir()
    (tmp_path / "studies/a/m1-s0/success.json").write_text('{"success_rate": 0.5, "test_wall_seconds": 720}')
    page = tmp_path / "page.md"
    page.write_text(f"before\n<!-- lead cost: studies/a studies/cal/* -->\nstale\n{END}\nafter\n")
    assert rewrite(page, tmp_path)
    assert page.read_text() == ("before\n<!-- lead cost: studies/a studies/cal/* -->\n"
                                "| study | cells | evolution (h) | success tests (h) |\n|---|---|---|---|\n"
                                "| studies/a | 2 | 1.5 | 0.2 |\n| studies/cal/* (2 studies) | 3 | 0.3 | 0.0 |\n"
                                f"| all | 5 | 1.8 | 0.2 |\n{END}\nafter\n")
    page.write_text(f"<!-- lead cost: studies/none -->\n{END}\n")
    with pytest.raises(KhepmjError, match="studies/none/summary.csv does not exist"):
        rewrite(page, tmp_path)


def test_a_broken_marker_or_a_missing_study_is_one_clear_error(tmp_path):
    _study(tmp_path, "")
    page = tmp_path / "page.md"
    page.write_text("<!-- lead table: studies/s -->\n| no end marker |\n")
    with pytest.raises(KhepmjError, match="has no '<!-- end of lead table -->'"):
        rewrite(page, tmp_path)
    page.write_text(f"<!-- lead table: studies/none -->\n{END}\n")
    with pytest.raises(KhepmjError, match="studies/none/methods.csv does not exist"):
        rewrite(page, tmp_path)
    assert page.read_text() == f"<!-- lead table: studies/none -->\n{END}\n"  # nothing written
    page.write_text(f"<!-- lead claims: studies/s -->\n{END}\n")
    with pytest.raises(KhepmjError, match="lead claims of studies/s: .*claims.csv does not exist"):
        rewrite(page, tmp_path)


def test_the_committed_reproduction_page_says_what_the_studies_say():
    done = subprocess.run([sys.executable, str(ROOT / "research/lead_tables.py"), "--check"],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr


def test_a_bad_page_is_one_line_and_exit_2(tmp_path):
    page = tmp_path / "page.md"
    page.write_text("<!-- lead table: studies/paper studies/open -->\n<!-- end of lead table -->\n")
    done = subprocess.run([sys.executable, str(ROOT / "research/lead_tables.py"), "--page", str(page)],
                          capture_output=True, text=True)
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert done.stderr.strip().splitlines() == [
        f"error: {page}: a lead table names one study, not 2 (studies/paper studies/open)"]
