"""research/ is not installed: its tests import its modules (lead_tables, model_failures, ...) from the folder
itself, and the tests' helpers (tests/cli.py) from tests/."""

import os
import sys
from pathlib import Path

# as tests/conftest.py: headless rendering, and no GLFW warning on a command's stderr
os.environ.setdefault("MUJOCO_GL", "egl")

RESEARCH = Path(__file__).resolve().parent.parent
for folder in (RESEARCH, RESEARCH.parent / "tests"):
    if str(folder) not in sys.path:
        sys.path.insert(0, str(folder))
