"""docs/REPRODUCTION.md's lead tables: written from the studies' methods.csv and claims.csv, the rest of the
page untouched."""

import subprocess
import sys
from pathlib import Path

import pytest

from khepmj.errors import KhepmjError
from khepmj.study.lead_tables import END, rewrite

ROOT = Path(__file__).resolve().parent.parent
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


CLAIMS_HEADER = ("claim,measure,first,second,sense,runs,effect,ci_low,ci_high,p_one_sided,"
                 "detectable_at_80_power,verdict\n")


def test_a_lead_claims_table_shows_the_judged_claims_only(tmp_path):
    _study(tmp_path, "")
    (tmp_path / "studies/s/claims.csv").write_text(
        CLAIMS_HEADER + "1,success,2,3,>,10 / 5,-14.6000,-26.0000,-2.9000,0.9800,21.0000,refuted\n"
                        "2,success,4,3,>,0 / 5,,,,,,not run\n"
                        "7,sharp_drops,7,8,>,10 / 10,3.2000,-1.1000,8.9000,0.2910,,not shown at this number of runs\n"
                        "12,nn_distance_mm,7,6,>,10 / 10,9.5300,-2.7000,21.2000,0.0530,19.0000,"
                        "not shown at this number of runs\n")
    page = tmp_path / "page.md"
    page.write_text(f"<!-- lead claims: studies/s -->\n{END}\n")
    assert rewrite(page, tmp_path)
    assert page.read_text().split("\n")[1:-2] == [
        "| # | claim | runs | effect [95 % CI] | p (one-sided) | verdict |", "|---|---|---|---|---|---|",
        "| 1 | method 3 is below method 2 (co-evolution alone does not beat the GA with random starts): 2 > 3 "
        "| 10 / 5 | -14.6 points [-26.0, -2.9] | 0.980 | refuted |",
        "| 7 | inter-generation fitness stabilises the run: fewer sharp drops (modified): 7 > 8 | 10 / 10 "
        "| +3.20 sharp drops a run [-1.10, +8.90] | 0.291 | not shown at this number of runs |",
        "| 12 | fitness sharing spreads the patterns (modified): 7 > 6 | 10 / 10 | +9.5 mm [-2.7, +21.2] | 0.053 "
        "| not shown at this number of runs |"]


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
    done = subprocess.run([sys.executable, str(ROOT / "scripts/lead_tables.py"), "--check"],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr
