"""The studies committed under studies/ are what their cells say: each report regenerates byte for byte, and
this checkout (its code and its MuJoCo) simulates them as their cells record, so they can be resumed and grown."""

import json
import shutil
from pathlib import Path

import pytest

from khepmj import config
from khepmj.sim.fingerprint import of_run
from khepmj.study.report import write_report
from khepmj.world.world import World

ROOT = Path(__file__).resolve().parent.parent
STUDIES = sorted(p.parent for p in (ROOT / "studies").glob("**/study.yaml"))
TABLES = ("report.md", "summary.csv", "methods.csv", "claims.csv")


@pytest.mark.parametrize("study", STUDIES, ids=[str(p.relative_to(ROOT)) for p in STUDIES])
def test_a_committed_report_regenerates_from_its_cells(study, tmp_path):
    copy = tmp_path / study.name
    # the cells' files and the study's definition, not the reports (a cell still running has no success.json)
    shutil.copytree(study, copy, ignore=shutil.ignore_patterns("checkpoint.npz", *TABLES, "*.png"))
    write_report(copy)
    for name in TABLES:
        assert (copy / name).read_bytes() == (study / name).read_bytes(), f"{study.relative_to(ROOT)}/{name}"


def test_the_committed_rl_report_regenerates_from_its_runs(tmp_path):
    from khepmj.rl.report import write_report

    copy = tmp_path / "rl"
    shutil.copytree(ROOT / "studies/rl", copy, ignore=shutil.ignore_patterns("model.zip", "*.log"))
    write_report(copy)
    for name in ("report.md", "summary.csv"):
        assert (copy / name).read_bytes() == (ROOT / "studies/rl" / name).read_bytes(), f"studies/rl/{name}"


@pytest.mark.parametrize("study", STUDIES, ids=[str(p.relative_to(ROOT)) for p in STUDIES])
def test_this_checkout_simulates_a_committed_study_as_its_cells_record(study):
    """A change of code or of MuJoCo that moves the physics must be deliberate: the study then needs running again
    (pyproject.toml pins mujoco for this: 4.1.0 gives another fingerprint, docs/REPRODUCTION.md)."""
    cell = next(p.parent for p in sorted(study.glob("*/cell.json")))
    recorded = json.loads((cell / "cell.json").read_text())
    cfg, _ = config.load(config_file=cell / "config.yaml")
    assert of_run(World(cfg.arena, model=cfg.world.model), cfg) == recorded["fingerprint"], (
        f"{cell.relative_to(ROOT)} was simulated with mujoco {recorded['mujoco']}")
