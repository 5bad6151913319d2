"""scripts/: the design card's commands are shims over `khepmj`; from a bare checkout they say how to install."""

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SHIMS = sorted(p for p in (ROOT / "scripts").glob("*.py") if "khepmj.cli.main import script" in p.read_text())


def test_the_design_cards_commands_are_shims():
    names = {p.name for p in SHIMS}
    assert {"coevolve.py", "evaluate.py", "render.py", "view.py", "study.py", "import_world.py"} <= names
    for p in SHIMS:
        assert "sys.path" not in p.read_text() and len(p.read_text().splitlines()) <= 10, p


@pytest.mark.parametrize("shim", SHIMS, ids=[p.stem for p in SHIMS])
def test_without_an_install_a_shim_says_how_in_one_line(shim, tmp_path):
    # -S: no site-packages, so neither khepmj nor its dependencies can be imported (a bare checkout)
    r = subprocess.run([sys.executable, "-S", str(shim), "--help"], capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 2 and r.stdout == ""
    assert len(r.stderr.strip().splitlines()) == 1 and "pip install -e ." in r.stderr, r.stderr


def test_a_shim_runs_its_command():
    r = subprocess.run([sys.executable, str(ROOT / "scripts" / "coevolve.py"), "--help"], capture_output=True,
                       text=True, cwd=ROOT)
    assert r.returncode == 0 and r.stdout.startswith("usage: khepmj evolve"), r.stderr


def test_every_command_answers_help():
    """`khepmj COMMAND --help` for each command (bench's main once took no argv and failed here)."""
    from khepmj.cli.main import COMMANDS
    from khepmj.config import PRESETS

    for name in COMMANDS:
        r = subprocess.run([sys.executable, "-m", "khepmj", name, "--help"], capture_output=True, text=True,
                           cwd=ROOT)
        assert r.returncode == 0 and r.stdout.startswith(f"usage: khepmj {name}"), (name, r.stderr[-500:])
        if name in ("evolve", "study"):  # the accepted presets and methods, said where they are chosen
            help_text = " ".join(r.stdout.split())
            assert all(f"{preset}:" in help_text for preset in PRESETS), help_text
            assert ("or 9-12 beyond it" if name == "evolve" else "1-12, e.g.") in help_text, help_text
