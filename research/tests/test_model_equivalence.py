"""research/model_equivalence.py: the two models it compares (--models), their summary and bad input."""

import subprocess
import sys
from pathlib import Path

import pytest
from cli import one_line_error

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "research"))

import model_equivalence  # noqa: E402


def test_the_summary_compares_the_two_models_given():
    rows = [{"method": 2, "seed": s, "trained_on": t, "rate_on_upright": u, "rate_on_planar": p}
            for s, (t, u, p) in enumerate([("upright", 0.60, 0.50), ("upright", 0.70, 0.66),
                                           ("planar", 0.52, 0.55), ("planar", 0.58, 0.61)])]
    cell = model_equivalence.summarise(rows, ("upright", "planar"))["2"]
    assert cell["max_gap_points"] == pytest.approx(10.0) and not cell["all_within_5_points"]
    assert cell["trained_upright_tested_upright"]["mean"] == pytest.approx(0.65)
    assert cell["trained_planar_tested_planar"]["mean"] == pytest.approx(0.58)
    assert cell["means_within_each_others_95_interval"]  # 0.65 in [0.01, 1.15] and 0.58 in [0.33, 0.97]


@pytest.mark.parametrize("models,line", [
    (["wheeled"], "--models wheeled: give two different robot models of wheeled, upright, planar"),
    (["planar", "planar"], "--models planar planar: give two different robot models of wheeled, upright, planar"),
    (["wheeled", "tracked"], "--models wheeled tracked: give two different robot models of wheeled, upright, "
                             "planar")])
def test_bad_models_are_refused_in_one_line(models, line):
    r = subprocess.run([sys.executable, str(ROOT / "research" / "model_equivalence.py"), "--models", *models,
                        "--studies", str(ROOT / "studies" / "paper")], capture_output=True, text=True, cwd=ROOT)
    assert one_line_error(r) == f"error: {line}"


def test_a_cell_evolved_on_neither_model_is_refused_in_one_line():
    r = subprocess.run([sys.executable, str(ROOT / "research" / "model_equivalence.py"), "--models", "upright",
                        "planar", "--studies", str(ROOT / "studies" / "paper"), "--methods", "2"],
                       capture_output=True, text=True, cwd=ROOT)
    assert one_line_error(r) == ("error: method 2 seed 0 was evolved on the wheeled model, not one of --models "
                                 "upright planar")
