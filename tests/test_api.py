"""The Python face (khepmj/__init__.py): evolve in memory gives the command's log rows; the README's snippet runs."""

import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import khepmj
from khepmj.evolution.coevolution import LOG_COLUMNS

ROOT = Path(__file__).resolve().parent.parent
ENV = {**os.environ, "PYTHONPATH": str(ROOT)}  # this checkout's khepmj, whichever copy is installed
SAME = [c for c in LOG_COLUMNS if c != "wall_seconds"]  # all but the clock


def test_evolve_in_memory_gives_the_log_rows_of_the_command(tmp_path):
    out = tmp_path / "run"
    r = subprocess.run([sys.executable, "-m", "khepmj", "evolve", "--method", "8", "--preset", "quick",
                        "--generations", "2", "--seed", "3", "--out", str(out), "--no-progress"],
                       capture_output=True, text=True, cwd=tmp_path, timeout=600, env=ENV)
    assert r.returncode == 0, r.stderr
    rows = []
    memory = khepmj.evolve(8, preset="quick", generations=2, seed=3, on_generation=rows.append)
    folder = khepmj.load_run(out)
    assert len(memory.log) == len(folder.log) == 2 and rows == memory.log
    for a, b in zip(memory.log, folder.log):
        assert {c: a[c] for c in SAME} == {c: b[c] for c in SAME}
    np.testing.assert_array_equal(memory.best, folder.best)
    assert memory.best_fitness == folder.best_fitness == folder.log[-1]["best_selection"]
    assert memory.path is None and folder.path == out


def test_evolve_into_a_folder_refuses_one_that_holds_files(tmp_path):
    (tmp_path / "keep.txt").write_text("mine")
    with pytest.raises(khepmj.KhepmjError, match="already exists"):
        khepmj.evolve(2, preset="quick", generations=1, out=tmp_path)
    assert (tmp_path / "keep.txt").read_text() == "mine"


def test_the_evaluator_comes_from_the_config():
    from khepmj import config

    cfg, _ = config.load(2, None, ["evaluation.max_steps=123", "world.model=planar"])
    world = khepmj.World(cfg.arena, cfg.world.model)
    sim = khepmj.evaluator_for(cfg, world)
    assert sim.max_steps == 123 and sim.world.robot_model == "planar"
    with pytest.raises(khepmj.KhepmjError, match="world.model"):
        khepmj.evaluator_for(cfg, khepmj.World(cfg.arena))


def test_an_unknown_arena_lists_the_shipped_ones():
    with pytest.raises(khepmj.KhepmjError, match=r"one of: .*paper"):
        khepmj.World("no-such-layout")


def test_the_readme_snippet_runs(tmp_path):
    text = (ROOT / "README.md").read_text()
    found = re.search(r"<!-- api-snippet -->\s*```python\n(.*?)```", text, re.S)
    assert found, "README.md has no ```python block after <!-- api-snippet -->"
    r = subprocess.run([sys.executable, "-c", found.group(1)], capture_output=True, text=True, cwd=tmp_path,
                       timeout=600, env=ENV)
    assert r.returncode == 0, r.stderr


def test_the_faces_examples_run():
    """The docstring examples of khepmj and khepmj.evolution.api (what `help(khepmj)` shows) run as written."""
    import doctest

    import khepmj.evolution.api as api

    for module in (khepmj, api):
        result = doctest.testmod(module)
        assert result.attempted > 0 and result.failed == 0, module.__name__
