"""The RL comparison's report (khepmj.rl.report): which curve point and which generation stand at a mark."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from khepmj.errors import KhepmjError
from khepmj.rl.report import ppo_at, rows, write_report

ROOT = Path(__file__).resolve().parent.parent


def _ppo(folder: Path, policy: str, seed: int, rates: list[float]) -> None:
    d = folder / f"ppo-{policy}-s{seed}"
    d.mkdir()
    curve = [[1_000_000 * (i + 1) + 4096, r] for i, r in enumerate(rates)]  # points just past each million
    (d / "result.json").write_text(json.dumps({"curve": curve, "success_rate": rates[-1]}))


def _replay(folder: Path, method: int, seed: int, marks: dict, total: int, checked: int, full=None) -> None:
    d = folder / f"m{method}-s{seed}"
    d.mkdir()
    s = {"generations": 10, "generations_checked_against_log": checked, "env_steps_total": total,
         "at_marks": [{"mark": m, "generation": g, "env_steps": m + 7, "success_rate": r}
                      for m, (g, r) in marks.items()]}
    if full is not None:
        s["full_run_success_rate"] = full
    (d / "steps.json").write_text(json.dumps(s))


def test_the_first_curve_point_at_or_past_the_mark_stands_for_it():
    curve = [[999_999, 0.1], [1_000_000, 0.2], [2_000_001, 0.3]]
    assert ppo_at(curve, 1_000_000) == (1_000_000, 0.2)
    assert ppo_at(curve, 1_500_000) == (2_000_001, 0.3)
    assert ppo_at(curve, 3_000_000) is None


def test_rows_and_report_from_a_folder(tmp_path):
    rates = [0.1] * 4 + [0.25] + [0.2] * 14 + [0.3]  # 20 points: 5M is the fifth, 20M the last
    _ppo(tmp_path, "mlp17", 0, rates)
    _ppo(tmp_path, "mlp17", 1, [0.05] * 20)
    (tmp_path / "ppo-mlp17-s2").mkdir()  # still running: no result.json, left out
    _replay(tmp_path, 8, 0, {5_000_000: (3, 0.4), 20_000_000: (16, 0.5)}, 20_000_007, checked=10)
    _replay(tmp_path, 8, 1, {5_000_000: (3, 0.6), 20_000_000: (16, 0.7)}, 20_000_007, checked=0)
    _replay(tmp_path, 2, 0, {5_000_000: (30, 0.45)}, 13_000_000, checked=10, full=0.55)
    table = rows(tmp_path)
    at = {(r["learner"], r["seed"], r["mark"]): r for r in table}
    assert at["PPO mlp17", 0, 5_000_000]["success_rate"] == 0.25
    assert at["PPO mlp17", 0, 20_000_000]["success_rate"] == 0.3
    assert ("PPO mlp17", 2, 5_000_000) not in at
    assert at["method 8", 1, 20_000_000]["success_rate"] == 0.7
    assert at["method 8", 0, 5_000_000]["checked"] is True and at["method 8", 1, 5_000_000]["checked"] is False
    # method 2 never reaches 20M: its whole run stands there, at its own (smaller) step count
    assert at["method 2", 0, 20_000_000]["success_rate"] == 0.55
    assert at["method 2", 0, 20_000_000]["env_steps"] == 13_000_000
    md = write_report(tmp_path).read_text()
    assert "| PPO mlp17 | 2 | 0.250, 0.050 | 0.150 | 0.050-0.250 |  |" in md
    assert "| method 8 | 2 | 0.400, 0.600 | 0.500 | 0.400-0.600 | 1 of 2 against their log.csv |" in md
    assert "method 2 (whole runs, fewer steps) | 1 | 0.550" in md
    assert "- method 8 > PPO mlp17: +0.350, one-sided rank test p = 0.167 (exact; 2 vs 2 runs" in md
    assert (tmp_path / "curve.png").stat().st_size > 0
    first = (tmp_path / "report.md").read_bytes(), (tmp_path / "summary.csv").read_bytes()
    write_report(tmp_path)
    assert ((tmp_path / "report.md").read_bytes(), (tmp_path / "summary.csv").read_bytes()) == first


def test_an_empty_or_missing_folder_is_one_clear_line(tmp_path):
    with pytest.raises(KhepmjError, match="no finished PPO run"):
        write_report(tmp_path)
    r = subprocess.run([sys.executable, str(ROOT / "scripts/rl_report.py"), str(tmp_path / "nope")],
                       capture_output=True, text=True)
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "no such folder" in r.stderr
    assert not (tmp_path / "nope").exists()


def test_a_broken_json_names_its_file(tmp_path):
    (tmp_path / "ppo-64x64-s0").mkdir()
    (tmp_path / "ppo-64x64-s0" / "result.json").write_text("{not json")
    with pytest.raises(KhepmjError, match="ppo-64x64-s0/result.json: not readable JSON"):
        write_report(tmp_path)
    (tmp_path / "ppo-64x64-s0" / "result.json").write_text('{"success_rate": 0.5}')
    with pytest.raises(KhepmjError, match="ppo-64x64-s0: its JSON lacks 'curve'"):
        write_report(tmp_path)
