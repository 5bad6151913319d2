"""research/render_costs.py: one render's cost by size and multisamples, written as JSON with its command."""

import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_every_size_and_multisampling_is_timed_drawing_and_reading(tmp_path):
    out = tmp_path / "costs.json"
    done = subprocess.run([sys.executable, str(ROOT / "research" / "render_costs.py"), "--frames", "2", "--json",
                           str(out)], capture_output=True, text=True, env={**os.environ, "PYTHONPATH": str(ROOT)},
                          cwd=ROOT, timeout=600)
    assert done.returncode == 0, done.stderr
    figures = json.loads(out.read_text())
    assert figures["command"].endswith(f"--frames 2 --json {out}") and figures["frames"] == 2
    cases = {(r["size"], r["multisamples"], r["depth"]) for r in figures["rows"]}
    assert cases == {(s, m, d) for s in (64, 480) for m in (4, 0) for d in (False, True)}
    assert all(r["render_ms"] > 0 and r["read_ms"] > 0 for r in figures["rows"])
    assert len(done.stdout.splitlines()) == 8
