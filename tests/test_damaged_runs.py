"""A run folder's file cut short (a disk filled, a copy interrupted) is refused in one line naming it,
by every command that reads it, and nothing in the folder is touched."""

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from cli import one_line_error

from khepmj.sim.tree import TreeController
from khepmj.world import motion

ROOT = Path(__file__).resolve().parent.parent
SCRIPTS = ROOT / "scripts"
# which command reads which file of a run folder (tree.npz: a distilled controller kept beside it)
READS = {
    "resume": ("config.yaml", "log.csv", "patterns.csv", "checkpoint.npz"),
    "evaluate": ("config.yaml", "best.npz", "tree.npz"),
    "render": ("config.yaml", "best.npz", "tree.npz"),
    "explain": ("config.yaml", "best.npz", "tree.npz"),
    "view": ("config.yaml", "best.npz", "tree.npz"),
}
CASES = [(command, name) for command, names in READS.items() for name in names]


@pytest.fixture(scope="module")
def run_folder(tmp_path_factory):
    """The quick preset's run, 2 generations, with a tree.npz beside its files."""
    out = tmp_path_factory.mktemp("damaged") / "run"
    r = subprocess.run([sys.executable, str(SCRIPTS / "coevolve.py"), "--preset", "quick", "--method", "5",
                        "--generations", "2", "--set", "run.grid_png=false", "--no-progress", "--out", str(out)],
                       capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    tree = TreeController(np.array([2, -1, -1]), np.array([400.0, 0, 0]), np.array([[1, 2], [-1, -1], [-1, -1]]),
                          np.array([motion.FORWARD, motion.TURN_LEFT, motion.FORWARD]), "paper", "wheeled")
    tree.save(out / "tree.npz")
    return out


def _command(command: str, run: Path, name: str, elsewhere: Path) -> list[str]:
    source = str(run / name) if name == "tree.npz" else str(run)
    return {
        "resume": [str(SCRIPTS / "coevolve.py"), "--resume", source, "--no-progress"],
        "evaluate": [str(SCRIPTS / "evaluate.py"), source, "--trials", "1", "--no-progress"],
        "render": [str(SCRIPTS / "render.py"), source, "--out", str(elsewhere / "v.mp4"), "--steps", "4"],
        "explain": [str(SCRIPTS / "explain.py"), source, "--out", str(elsewhere / "explained")],
        # the viewer checks its inputs before it looks for a display, so no display is needed here
        "view": [str(SCRIPTS / "view.py"), source, "--steps", "4"],
    }[command]


@pytest.mark.parametrize("command, name", CASES, ids=[f"{c}-{n}" for c, n in CASES])
def test_a_file_cut_short_is_one_line_naming_it(run_folder, command, name, tmp_path):
    run = tmp_path / "run"
    shutil.copytree(run_folder, run)
    cut = run / name
    data = cut.read_bytes()
    cut.write_bytes(data[:len(data) // 2])
    before = {p.name: p.read_bytes() for p in run.iterdir()}
    elsewhere = tmp_path / "out"
    elsewhere.mkdir()
    r = subprocess.run([sys.executable, *_command(command, run, name, elsewhere)], capture_output=True, text=True,
                       cwd=ROOT, timeout=300)
    line = one_line_error(r)
    assert str(cut) in line, line
    assert {p.name: p.read_bytes() for p in run.iterdir()} == before, "nothing in the folder changed"
    assert list(elsewhere.iterdir()) == [], "nothing written"


def test_a_checkpoint_gone_from_a_run_past_generation_0_is_refused_and_nothing_is_wiped(run_folder, tmp_path):
    """A run folder without its checkpoint.npz (deleted, or copied without it as the studies' committed cells
    are) would start again from generation 0 and rewrite its log: --resume refuses it in one line instead."""
    run = tmp_path / "run"
    shutil.copytree(run_folder, run)
    (run / "checkpoint.npz").unlink()
    before = {p.name: p.read_bytes() for p in run.iterdir()}
    r = subprocess.run([sys.executable, *_command("resume", run, "", tmp_path)], capture_output=True, text=True,
                       cwd=ROOT, timeout=300)
    line = one_line_error(r)
    assert f"{run / 'checkpoint.npz'}: missing" in line and "holds 2 generations" in line, line
    assert f"--config {run / 'config.yaml'}" in line
    assert {p.name: p.read_bytes() for p in run.iterdir()} == before, "nothing in the folder changed"
