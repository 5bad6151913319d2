"""khepmj: Sakamoto and Zhao's co-evolution of Khepera controllers, on MuJoCo.

    >>> import khepmj
    >>> world = khepmj.World("paper")                          # a shipped arena (or an arena file)
    >>> run = khepmj.evolve(8, preset="quick", generations=2)  # in memory; out="runs/x" writes a run folder
    >>> rate = khepmj.success_rate(run, trials=1)["success_rate"]
    >>> 0.0 <= rate <= 1.0
    True

The same work from the shell is `khepmj evolve`, `khepmj evaluate`, `khepmj render` (`khepmj --help`).
"""

import os
import warnings

os.environ.setdefault("PYGLFW_PREVIEW", "1")
# dm_control's import starts GLFW, which warns on every machine without a display (or with one it
# cannot open): before any import of it. khepmj renders off-screen without GLFW (khepmj.viz.gl), and
# the viewer says why it cannot open a window in its own words (khepmj.viz.viewer.display_problem)
warnings.filterwarnings("ignore", message=".*(DISPLAY environment variable|Failed to open display|"
                        "Failed to connect to display).*")

from khepmj.envs import gym as _gym  # noqa: E402, F401  (registers khepmj/Khepera-v0 with Gymnasium)
from khepmj.errors import KhepmjError  # noqa: E402
from khepmj.evolution.api import Run, evolve, load_run, success_rate  # noqa: E402
from khepmj.evolution.loader import load_controller  # noqa: E402
from khepmj.sim import BatchSimulator, Jobs, Outcomes  # noqa: E402
from khepmj.sim.controller import GENOME_LENGTH  # noqa: E402
from khepmj.sim.from_config import evaluator_for, settings_for  # noqa: E402
from khepmj.world import World  # noqa: E402

__all__ = ["KhepmjError", "World", "evolve", "load_run", "success_rate", "Run", "load_controller",
           "evaluator_for", "settings_for", "BatchSimulator", "Jobs", "Outcomes", "GENOME_LENGTH"]
__version__ = "0.1.0"
