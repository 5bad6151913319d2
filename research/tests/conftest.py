"""research/ is not installed: its tests import its modules (lead_tables, ...) from the folder itself."""

import os
import sys
from pathlib import Path

# as tests/conftest.py: headless rendering, and no GLFW warning on a command's stderr
os.environ.setdefault("MUJOCO_GL", "egl")

RESEARCH = Path(__file__).resolve().parent.parent
if str(RESEARCH) not in sys.path:
    sys.path.insert(0, str(RESEARCH))
