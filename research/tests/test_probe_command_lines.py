"""Every probe in research/ answers a mistake on its command line as the khepmj commands do: one `error:` line
naming the option, exit 2, no usage dump and no traceback."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PROBES = sorted(p.name for p in (ROOT / "research").glob("*.py") if "argparse" in p.read_text()
                or "Parser(" in p.read_text())


def test_the_probes_are_found():
    assert {"bench_physics.py", "lead_tables.py", "model_failures.py", "render_costs.py"} <= set(PROBES)


@pytest.mark.parametrize("probe", PROBES)
def test_an_unknown_option_is_one_line_and_exit_2(probe):
    done = subprocess.run([sys.executable, str(ROOT / "research" / probe), "--no-such-option"], capture_output=True,
                          text=True, env={**os.environ, "PYTHONPATH": str(ROOT)}, cwd=ROOT, timeout=300)
    assert done.returncode == 2, done.stderr
    lines = done.stderr.splitlines()
    # a probe with a required argument names that first (argparse checks it before unknown options)
    assert len(lines) == 1 and lines[0].startswith(f"error: {probe}: ") and lines[0].endswith(f"(see {probe} --help)")
    assert "--no-such-option" in lines[0] or "required" in lines[0]
