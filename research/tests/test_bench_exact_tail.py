"""research/bench_exact_tail.py: the counted tail against the listing it replaced, equal on every draw, both timed."""

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_the_counted_and_listed_tails_agree_and_are_timed():
    done = subprocess.run([sys.executable, str(ROOT / "research" / "bench_exact_tail.py"), "--samples", "20",
                           "--seed", "3"], capture_output=True, text=True, env={**os.environ, "PYTHONPATH": str(ROOT)},
                          cwd=ROOT, timeout=300)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[0] == "100 tails of 20 tied pairs: the same float from both"
    assert lines[1].startswith("10 vs 10, median of 9: listed ") and " ratio " in lines[1]
