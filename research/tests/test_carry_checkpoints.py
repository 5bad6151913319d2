"""research/carry_checkpoints.sh: an unfinished cell's checkpoint is copied where a fresh machine keeps files,
and put back only where it is missing and the cell's log holds every generation before it; the cell is
mirrored into the checkout too, for a machine that lost the worktree."""

import os
import shutil
import subprocess
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "research" / "carry_checkpoints.sh"


def _cell(root: Path, name: str, generation: int, log_rows: int, finished: bool = False) -> Path:
    cell = root / "studies" / "open" / name
    cell.mkdir(parents=True)
    np.savez(cell / "checkpoint.npz", generation=np.int64(generation))
    (cell / "log.csv").write_text("generation\n" + "".join(f"{g}\n" for g in range(log_rows)))
    if finished:
        (cell / "success.json").write_text("{}")
    return cell


def _run(worktree: Path, *args, mirror: Path | None = None):
    env = dict(os.environ, CARRY_TO=str(mirror or worktree.parent / "carried"))  # never this checkout's
    return subprocess.run(["bash", str(SCRIPT), str(worktree), *args], capture_output=True, text=True,
                          timeout=60, env=env)


def test_carried_then_put_back_only_where_missing_and_the_log_reaches_it(tmp_path):
    tmp_path = tmp_path / "wt"
    running = _cell(tmp_path, "m3-s2", 9, 9)
    behind = _cell(tmp_path, "m4-s2", 5, 7)   # log rows past the checkpoint: a kill between the writes
    short = _cell(tmp_path, "m5-s2", 6, 4)    # a log older than the checkpoint: a hole if resumed
    done = _cell(tmp_path, "m3-s1", 100, 100, finished=True)
    (done / "checkpoint.carried.npz").write_bytes(b"stale")
    assert _run(tmp_path, "--once").returncode == 0
    for cell in (running, behind, short):
        assert (cell / "checkpoint.carried.npz").read_bytes() == (cell / "checkpoint.npz").read_bytes()
    assert not (done / "checkpoint.carried.npz").exists(), "a finished cell carries nothing"
    assert not list(tmp_path.glob("**/.checkpoint.carried.part"))

    # the fresh machine: the files git ignores are gone
    for cell in (running, behind, short, done):
        (cell / "checkpoint.npz").unlink()
    (running / "checkpoint.npz").write_bytes(b"this machine's own")  # kept: it is newer than any carried one
    r = _run(tmp_path, "--restore")
    assert r.returncode == 0, r.stderr
    assert (running / "checkpoint.npz").read_bytes() == b"this machine's own"
    assert (behind / "checkpoint.npz").read_bytes() == (behind / "checkpoint.carried.npz").read_bytes()
    assert not (short / "checkpoint.npz").exists() and not (done / "checkpoint.npz").exists()
    assert r.stdout.splitlines() == [
        "put back studies/open/m4-s2/checkpoint.npz: generation 5 (carried from the last machine)",
        "studies/open/m5-s2: the carried checkpoint is at generation 6, its log holds 4: the cell starts over"]


def test_an_unknown_option_is_one_line_and_exit_2(tmp_path):
    r = _run(tmp_path, "--often")
    assert r.returncode == 2 and r.stderr == "error: carry_checkpoints.sh: --often: expected --once or --restore\n"


def test_a_lost_worktree_gets_its_running_cell_back_from_the_mirror(tmp_path):
    wt, mirror = tmp_path / "wt", tmp_path / "checkout" / ".carried"
    running = _cell(wt, "m5-s4", 3, 4)
    (running / "cell.json").write_text('{"method": 5}')
    _cell(wt, "m5-s3", 100, 100, finished=True)
    assert _run(wt, "--once", mirror=mirror).returncode == 0
    kept = mirror / "open" / "m5-s4"
    assert sorted(p.name for p in kept.iterdir()) == ["cell.json", "checkpoint.carried.npz", "log.csv"]
    assert (kept / "checkpoint.carried.npz").read_bytes() == (running / "checkpoint.npz").read_bytes()
    assert not (mirror / "open" / "m5-s3").exists(), "a finished cell is not mirrored"

    shutil.rmtree(wt)  # the fresh machine: the worktree is gone, the checkout kept
    (wt / "studies" / "open").mkdir(parents=True)
    r = _run(wt, "--restore", mirror=mirror)
    assert r.returncode == 0, r.stderr
    back = wt / "studies" / "open" / "m5-s4"
    assert (back / "checkpoint.npz").read_bytes() == (kept / "checkpoint.carried.npz").read_bytes()
    assert (back / "cell.json").read_text() == '{"method": 5}' and (back / "log.csv").exists()
    assert r.stdout.splitlines() == [
        "copied studies/open/m5-s4 from .carried/ (the worktree was lost with the last machine)",
        "put back studies/open/m5-s4/checkpoint.npz: generation 3 (carried from the last machine)"]
    assert not list(wt.glob("**/.*.part"))

    # the cell finishes: its mirror goes, and no empty folder is left in the checkout
    (back / "success.json").write_text("{}")
    assert _run(wt, "--once", mirror=mirror).returncode == 0
    assert not mirror.exists()
