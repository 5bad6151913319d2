"""research/'s tests run with `make test`: its probes and the tests/ helpers (cli.py) importable."""

import os
import sys
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")
ROOT = Path(__file__).resolve().parents[2]
for folder in (ROOT / "research", ROOT / "tests"):
    if str(folder) not in sys.path:
        sys.path.insert(0, str(folder))
