"""Bad config input, from a file or a flag, refused in one line before anything is made or printed."""

import json
import subprocess
import sys
from pathlib import Path

import pytest
from cli import one_line_error

from khepmj import config
from khepmj.evolution.runs import RunDir, new_run

ROOT = Path(__file__).resolve().parent.parent
# -m from the checkout's root: this checkout's khepmj, whichever is installed
KHEPMJ = [sys.executable, "-m", "khepmj"]
TINY = ["--preset", "quick", "--generations", "1", "--set", "robots.population=4", "--threads", "1",
        "--no-progress"]


def _run(command, args, cwd=ROOT):
    return subprocess.run(KHEPMJ + [command] + args, capture_output=True, text=True, cwd=cwd)


def _evolve(args, tmp_path):
    """One line, and no --out folder made."""
    out = tmp_path / "out"
    line = one_line_error(_run("evolve", TINY + args + ["--out", str(out)]))
    assert not out.exists(), line
    return line


def test_base_cycles_and_non_names(tmp_path):
    me = tmp_path / "self.yaml"
    me.write_text("base: self.yaml\n")
    line = _evolve(["--config", str(me)], tmp_path)
    assert f"{me}: 'base: self.yaml' makes a cycle ({me} -> {me})" in line
    (tmp_path / "a.yaml").write_text("base: b.yaml\n")
    (tmp_path / "b.yaml").write_text("base: a.yaml\nseed: 1\n")
    line = _evolve(["--config", str(tmp_path / "a.yaml")], tmp_path)
    assert f"({tmp_path / 'a.yaml'} -> {tmp_path / 'b.yaml'} -> {tmp_path / 'a.yaml'})" in line
    for value in ("5", "[a, b]"):
        me.write_text(f"base: {value}\n")
        assert f"{me}: 'base' must be a file name" in _evolve(["--config", str(me)], tmp_path)


@pytest.mark.parametrize("assignment,key", [
    ("robots.selection_rate=.nan", "'robots.selection_rate' = nan"),
    ("robots.crossover_rate=.nan", "'robots.crossover_rate' = nan"),
    ("patterns.mutation_sigma_mm=.inf", "'patterns.mutation_sigma_mm' = inf"),
    ("robots.init_sigma=.inf", "'robots.init_sigma' = inf"),
    ("coevolution.fixed_start=[500,500,.nan]", "'coevolution.fixed_start[2]' = nan"),
])
def test_numbers_must_be_finite(assignment, key, tmp_path):
    line = _evolve(["--set", assignment], tmp_path)
    assert "method5.yaml with --set: " + key + " is not a finite number" in line


def test_numbers_in_a_file_must_be_finite(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("base: " + str(ROOT / "configs" / "method1.yaml") + "\nrobots:\n  mutation_rate: -.inf\n")
    assert f"{bad}: 'robots.mutation_rate' = -inf is not a finite" in _evolve(["--config", str(bad)], tmp_path)


def test_duplicate_keys(tmp_path):
    bad = tmp_path / "dup.yaml"
    bad.write_text("method: 5\nrobots:\n  population: 4\nmethod: 6\n")
    assert f"config file {bad} line 4: key 'method' given twice (first at line 1)" in _evolve(
        ["--config", str(bad)], tmp_path)
    bad.write_text("methods: 2\nseeds: 0\nseeds: 1\n")
    line = one_line_error(_run("study", ["--config", str(bad), "--out", str(tmp_path / "st")]))
    assert f"study file {bad} line 3: key 'seeds' given twice" in line
    # a run folder's config.yaml, edited by hand
    run = tmp_path / "run"
    RunDir.create(run, config.load(2)[0].to_dict())
    (run / "config.yaml").write_text((run / "config.yaml").read_text() + "seed: 3\n")
    line = one_line_error(_run("evolve", ["--resume", str(run)]))
    assert f"{run / 'config.yaml'} line" in line and "key 'seed' given twice" in line


def test_top_k_within_the_populations(tmp_path):
    line = _evolve(["--method", "6", "--set", "robots.population=30", "--set", "coevolution.top_k=50"], tmp_path)
    assert "'coevolution.top_k' = 50 is larger than the 30 of robots.population" in line
    # the standard scheme has no top k: not refused there
    config.load(5, overrides=["coevolution.top_k=50", "robots.population=30"])


def test_flags_are_named(tmp_path):
    assert _evolve(["--method", "0"], tmp_path).startswith("error: --method 0: unknown method 0 (accepted: 1 to 12")
    assert "--threads 0: 'run.threads' = 0 is out of range" in _evolve(["--threads", "0"], tmp_path)
    assert "--generations 0: 'generations'" in _evolve(["--generations", "0"], tmp_path)
    assert "--seed -1: 'seed'" in _evolve(["--seed", "-1"], tmp_path)


@pytest.fixture
def run_folder(tmp_path):
    """A run folder as `khepmj evolve` makes it, before its first generation (method 2)."""
    run = tmp_path / "run"
    RunDir.create(run, config.load(2, overrides=["generations=1"])[0].to_dict())
    return run


def test_resume_names_what_was_given(run_folder, tmp_path):
    before = {p.name: p.read_bytes() for p in run_folder.iterdir()}
    resume = ["--resume", str(run_folder)]
    line = one_line_error(_run("evolve", resume + ["--config", str(ROOT / "configs" / "method3.yaml")]))
    assert "at 'method' (run: 2, given: 3)" in line and "--method" not in line
    assert "--method 0: unknown method" in one_line_error(_run("evolve", resume + ["--method", "0"]))
    other = tmp_path / "other"
    line = one_line_error(_run("evolve", ["--resume", str(run_folder), "--out", str(other)]))
    assert line.startswith(f"error: --out {other}: --resume continues the run in its own folder")
    assert not other.exists()
    assert {p.name: p.read_bytes() for p in run_folder.iterdir()} == before


def test_out_that_cannot_be_a_run_folder(tmp_path):
    file = tmp_path / "exist.json"
    file.write_text("{}\n")
    assert f"--out {file}: is a file, not a run folder" in one_line_error(_run("evolve", TINY + ["--out", str(file)]))
    line = one_line_error(_run("evolve", TINY + ["--out", str(file / "sub")]))
    assert f"--out {file / 'sub'}: cannot be made" in line
    assert "cannot be made" in one_line_error(_run("evolve", TINY + ["--out", "/proc/khepmj-x"]))
    assert file.read_text() == "{}\n"


def test_a_run_that_fails_before_its_first_generation_is_taken_back(tmp_path):
    cfg = config.load(2)[0].to_dict()
    made = tmp_path / "made"
    with pytest.raises(RuntimeError), new_run(made, cfg):
        raise RuntimeError("setup failed")
    assert not made.exists()
    empty = tmp_path / "empty"  # there before: emptied of what the run wrote, itself kept
    empty.mkdir()
    with pytest.raises(RuntimeError), new_run(empty, cfg):
        raise RuntimeError("setup failed")
    assert empty.is_dir() and not any(empty.iterdir())
    kept = tmp_path / "kept"  # a generation saved (a row in log.csv): nothing removed
    with pytest.raises(RuntimeError), new_run(kept, cfg) as rundir:
        (rundir.path / "log.csv").write_text((rundir.path / "log.csv").read_text() + "0\n")
        raise RuntimeError("later")
    assert (kept / "log.csv").read_text().endswith("0\n") and (kept / "config.yaml").is_file()


def test_demo_preset_help_says_the_method_is_the_configs():
    r = _run("evolve", ["--help"])
    assert "demo: method 2" not in r.stdout and "make demo" in r.stdout


# -- khepmj study --config FILE, and a study folder's own study.yaml ---------------------------------

@pytest.mark.parametrize("text,want", [
    ("methods: abc", "'methods' = abc: 'abc' does not parse"),
    ("test_trials: -1", "'test_trials' must be an integer of at least 1"),
    ("generations: abc", "'generations' must be an integer of at least 1"),
    ("set: robots.population=5", "'set' must be a mapping of config keys to values"),
    ("arena: 5", "'arena' must be an arena file or name"),
    ("seeds: -5", "'seeds' = -5"),  # named though --seeds replaces it
    ("test_seed: x", "'test_seed' must be a non-negative integer"),
    ("set: {robots.selection_rate: .nan}", "'set.robots.selection_rate' = nan is not a finite number"),
])
def test_study_file_values(text, want, tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text(text + "\n")
    out = tmp_path / "st"
    line = one_line_error(_run("study", ["--config", str(path), "--seeds", "0", "--methods", "2", "--out", str(out)]))
    assert f"study file {path}: {want}" in line and "--" not in line.split(want)[0]
    assert not out.exists()


def test_study_flags_are_named(tmp_path):
    line = one_line_error(_run("study", ["--threads", "0", "--out", str(tmp_path / "st")]))
    assert line.startswith("error: --threads 0: 'run.threads'")


def test_study_help_lists_test_seed():
    assert "test_seed" in _run("study", ["--help"]).stdout.replace("\n", " ")


def test_a_finished_cell_without_cell_json(tmp_path):
    from khepmj.study.folder import Definition, write_definition

    root = tmp_path / "st"
    root.mkdir()
    write_definition(root, Definition([2], [0], "empty", "quick", 1, {"robots.population": 4}, 1, 0))
    (root / "m2-s0").mkdir()
    (root / "m2-s0" / "success.json").write_text(json.dumps({"success_rate": 0.0}) + "\n")
    line = one_line_error(_run("study", ["--out", str(root)]))
    assert "cell m2-s0: its cell.json (what simulated it) is missing" in line and "None" not in line
    (root / "m2-s0" / "cell.json").write_text("[1, 2]\n")
    assert "holds no fingerprint" in one_line_error(_run("study", ["--out", str(root)]))
