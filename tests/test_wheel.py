"""The wheel as a user installs it: built, installed (not editable) into a fresh venv outside the checkout,
and used from an empty folder: the command, `python -m khepmj`, the Python face and the Gymnasium env."""

import os
import subprocess
import sys
import venv
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SNIPPET = """
import sys, gymnasium, khepmj
assert khepmj.__file__.startswith(sys.prefix), khepmj.__file__
w = khepmj.World("paper")
assert w.arena_path.name == "paper.xml"
run = khepmj.evolve(8, preset="quick", generations=2)
assert len(run.log) == 2
env = gymnasium.make("khepmj/Khepera-v0")
env.reset(seed=0)
env.close()
print("ok")
"""


def sh(args, cwd, timeout=900):
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}  # only what is installed
    r = subprocess.run([str(a) for a in args], capture_output=True, text=True, cwd=cwd, timeout=timeout, env=env)
    assert r.returncode == 0, f"{' '.join(map(str, args))}\n{r.stdout[-2000:]}\n{r.stderr[-2000:]}"
    return r.stdout


def test_the_installed_wheel_works_outside_the_checkout(tmp_path):
    wheels = tmp_path / "wheels"
    # the build uses this interpreter's setuptools (no network needed beyond what `make test` installed)
    sh([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", ROOT, "-w", wheels],
       tmp_path)
    wheel = next(wheels.glob("khepmj-*.whl"))
    env = tmp_path / "venv"
    # the dependencies (mujoco, dm-control, gymnasium, ...) come from this interpreter's site-packages;
    # khepmj itself only from the wheel
    venv.create(env, system_site_packages=True)  # no pip of its own (ensurepip costs 5 s): this one installs
    py, khepmj_cmd = env / "bin" / "python", env / "bin" / "khepmj"
    sh([sys.executable, "-m", "pip", "--python", py, "install", "-q", "--no-deps", "--force-reinstall", wheel],
       tmp_path)
    work = tmp_path / "empty"
    work.mkdir()
    sh([khepmj_cmd, "evolve", "--method", "2", "--preset", "quick", "--generations", "2", "--out", "X",
        "--no-progress"], work)
    sh([khepmj_cmd, "evaluate", "X", "--trials", "1", "--json", "r.json"], work)
    assert (work / "r.json").is_file()
    sh([khepmj_cmd, "render", "X", "--out", "x.gif", "--starts", "1"], work)
    assert (work / "x.gif").stat().st_size > 0
    assert "evolve" in sh([py, "-m", "khepmj", "--help"], work)
    assert sh([py, "-c", SNIPPET], work).strip().endswith("ok")
    assert (work / "X" / "config.yaml").read_text().count("arena: arena/paper.xml") == 1
