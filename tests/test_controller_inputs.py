"""The commands that read a controller (evaluate, render, view, explain) and bench, rl, rl-report and
import-world: each bad input is one `error:` line and exit 2, refused before any work, nothing written."""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from cli import one_line_error

from khepmj.cli.common import refuse_existing
from khepmj.errors import KhepmjError

ROOT = Path(__file__).resolve().parent.parent
RUN = ROOT / "studies" / "paper" / "m2-s0"  # a committed run: copied, never written


def khepmj(*args, cwd=ROOT):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}  # this checkout's khepmj, whatever is installed
    return subprocess.run([sys.executable, "-m", "khepmj", *map(str, args)], capture_output=True, text=True,
                          cwd=cwd, env=env, timeout=300)


@pytest.fixture
def run(tmp_path):
    """A small run folder: the committed run's controller, tested 6 steps in the empty arena."""
    folder = tmp_path / "run"
    folder.mkdir()
    shutil.copy(RUN / "best.npz", folder / "best.npz")
    (folder / "config.yaml").write_text("arena: empty\nevaluation:\n  max_steps: 6\n")
    return folder


def listing(folder: Path) -> dict:
    return {p.relative_to(folder): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


# each command that reads a controller, with the output it needs to run at all
COMMANDS = {"evaluate": [], "render": ["--out", "{tmp}/v.gif"], "view": [], "explain": ["--out", "{tmp}/ex"]}


def command(name, source, tmp_path, *extra):
    return [name, source, *(a.format(tmp=tmp_path) for a in COMMANDS[name]), *extra]


@pytest.mark.parametrize("name", COMMANDS)
def test_a_negative_seed_is_refused_by_argparse(name, run, tmp_path):
    line = one_line_error(khepmj(*command(name, run, tmp_path, "--seed", "-1")))
    assert "--seed" in line and "0 or more" in line
    assert not (tmp_path / "v.gif").exists() and not (tmp_path / "ex").exists()


@pytest.mark.parametrize("name", ["evaluate", "explain"])
@pytest.mark.parametrize("threads", ["0", "-2"])
def test_threads_below_one_are_refused(name, threads, run, tmp_path):
    line = one_line_error(khepmj(*command(name, run, tmp_path, "--threads", threads)))
    assert "--threads" in line and "1 or more" in line


@pytest.mark.parametrize("name", COMMANDS)
def test_an_npy_source_says_what_source_accepts(name, tmp_path):
    np.save(tmp_path / "arr.npy", np.zeros(323))
    line = one_line_error(khepmj(*command(name, tmp_path / "arr.npy", tmp_path)))
    assert f"{tmp_path / 'arr.npy'}: an .npy array" in line and "run folder" in line and "key 'genome'" in line


@pytest.mark.parametrize("genome, why", [(np.zeros(5), "323 weights"), (np.full(323, np.nan), "finite")])
def test_a_bad_genome_names_its_file(genome, why, tmp_path):
    np.savez(tmp_path / "bad.npz", genome=genome)
    line = one_line_error(khepmj("evaluate", tmp_path / "bad.npz"))
    assert f"{tmp_path / 'bad.npz'}: key 'genome'" in line and why in line


@pytest.mark.parametrize("name", COMMANDS)
def test_an_unknown_key_in_a_runs_config_is_refused(name, tmp_path):
    shutil.copytree(RUN, tmp_path / "run")
    with open(tmp_path / "run" / "config.yaml", "a") as f:
        f.write("foo: 1\n")
    line = one_line_error(khepmj(*command(name, tmp_path / "run", tmp_path)))
    assert f"{tmp_path / 'run' / 'config.yaml'}: unknown key 'foo'" in line


def test_a_run_folder_without_config_yaml_is_refused(run):
    (run / "config.yaml").unlink()
    line = one_line_error(khepmj("evaluate", run))
    assert f"run folder {run} has no config.yaml" in line and str(run / "best.npz") in line


@pytest.mark.parametrize("args", [["--batch", "0"], ["--batch", "-1"], ["--vector", "-3"], ["--vector", "0"],
                                  ["--repeats", "0"], ["--generations", "0", "5"], ["--generations", "1", "99"],
                                  ["--steps", "0"], ["--arena", "nonexist"], ["--threads", "0"]])
def test_bench_sizes_are_checked_before_any_output(args):
    line = one_line_error(r := khepmj("bench", *args))
    assert args[0] in line or args[1] in line
    assert r.stdout == ""


def test_a_flag_shows_no_default_in_help():
    text = " ".join(khepmj("bench", "--help").stdout.split())
    assert "--no-before skip timing" in text and "default: True" not in text
    assert "--batch BATCH robots per batch (default: 600)" in text  # a valued option still shows its own


def test_refuse_existing_folders_and_paths_under_files(tmp_path):
    (tmp_path / "dir.png").mkdir()
    (tmp_path / "file").write_text("")
    for force in (False, True):
        with pytest.raises(KhepmjError, match="is a folder, not a file"):
            refuse_existing([("--png", tmp_path / "dir.png")], force)
        with pytest.raises(KhepmjError, match=f"{tmp_path / 'file'} is a file, not a folder"):
            refuse_existing([("--json", tmp_path / "file" / "sub" / "x.json")], force)
    refuse_existing([("--json", tmp_path / "new" / "x.json")], False)  # made when written


@pytest.mark.parametrize("option", ["--json", "--png"])
def test_evaluate_refuses_a_folder_as_output_before_the_test(option, run, tmp_path):
    (tmp_path / "out.png").mkdir()
    line = one_line_error(khepmj("evaluate", run, option, tmp_path / "out.png", "--force"))
    assert "is a folder, not a file" in line and "pass --force" not in line


def test_evaluate_makes_the_folder_of_its_json_as_of_its_png(run, tmp_path):
    r = khepmj("evaluate", run, "--trials", "1", "--threads", "1", "--no-progress", "--json",
               tmp_path / "a" / "b" / "x.json", "--png", tmp_path / "c" / "x.png")
    assert r.returncode == 0, r.stderr[-1000:]
    assert json.loads((tmp_path / "a" / "b" / "x.json").read_text())["trials"] == 1
    assert (tmp_path / "c" / "x.png").is_file()


def test_rl_refuses_an_out_that_is_no_ppo_run(tmp_path):
    shutil.copytree(RUN, tmp_path / "evo")
    before = listing(tmp_path / "evo")
    line = one_line_error(khepmj("rl", "--out", tmp_path / "evo", "--steps", "1000"))
    assert "best.npz" in line and "not a PPO run" in line
    # a config.json beside an evolution run's files (what the old rl left there) is no PPO run either
    (tmp_path / "evo" / "config.json").write_text("{}")
    before[Path("config.json")] = b"{}"
    assert "not a PPO run" in one_line_error(khepmj("rl", "--out", tmp_path / "evo", "--steps", "1000"))
    assert listing(tmp_path / "evo") == before
    (tmp_path / "ppo").mkdir()
    (tmp_path / "ppo" / "config.json").write_text(json.dumps({"budget": 5}))
    line = one_line_error(khepmj("rl", "--out", tmp_path / "ppo", "--steps", "1000"))
    assert "other settings" in line and listing(tmp_path / "ppo") == {Path("config.json"): b'{"budget": 5}'}


@pytest.mark.parametrize("starts", ["0", "101"])
def test_render_starts_out_of_range_says_the_range(starts, run, tmp_path):
    line = one_line_error(khepmj("render", run, "--out", tmp_path / "v.gif", "--starts", starts))
    assert f"--starts '{starts}'" in line and "1 to 100" in line and not (tmp_path / "v.gif").exists()


def test_render_help_documents_an_x_y_start():
    assert "x,y alone: heading 0" in " ".join(khepmj("render", "--help").stdout.split())


def test_render_fps_is_named(run, tmp_path):
    line = one_line_error(khepmj("render", run, "--out", tmp_path / "v.gif", "--fps", "0"))
    assert line.startswith("error: --fps 0:")


def test_rl_report_says_what_structure_it_expects(tmp_path):
    (tmp_path / "ppo-mlp17-s0").mkdir()
    (tmp_path / "ppo-mlp17-s0" / "result.json").write_text("[1, 2]\n")
    line = one_line_error(khepmj("rl-report", tmp_path))
    assert "holds a JSON list, not a mapping with 'curve'" in line and "list indices" not in line


def test_khepmj_alone_lists_the_commands():
    r = khepmj()
    assert r.returncode == 0 and "commands:" in r.stdout and "evaluate" in r.stdout and r.stderr == ""


def test_import_world_out_must_be_xml(tmp_path):
    (tmp_path / "t.world").write_text("")
    line = one_line_error(khepmj("import-world", tmp_path / "t.world", "--out", tmp_path / "o5.txt"))
    assert "--out" in line and ".xml" in line and not (tmp_path / "o5.txt").exists()
