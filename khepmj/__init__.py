"""khepmj: Sakamoto and Zhao's co-evolution of Khepera controllers, on MuJoCo.

    >>> import khepmj
    >>> world = khepmj.World("paper")                          # a shipped arena (or an arena file)
    >>> run = khepmj.evolve(8, preset="quick", generations=2)  # in memory; out="runs/x" writes a run folder
    >>> rate = khepmj.success_rate(run, trials=1)["success_rate"]
    >>> 0.0 <= rate <= 1.0
    True

The same work from the shell is `khepmj evolve`, `khepmj evaluate`, `khepmj render` (`khepmj --help`).
The names below load on first use, so that `import khepmj` (and the `khepmj` command, before it knows
which OpenGL back end MuJoCo can use) imports no MuJoCo.
"""

import importlib
import os
import warnings
from typing import TYPE_CHECKING

os.environ.setdefault("PYGLFW_PREVIEW", "1")
# dm_control's import starts GLFW, which warns on every machine without a display (or with one it
# cannot open): before any import of it. khepmj renders off-screen without GLFW (khepmj.viz.gl), and
# the viewer says why it cannot open a window in its own words (khepmj.viz.viewer.display_problem)
warnings.filterwarnings("ignore", message=".*(DISPLAY environment variable|Failed to open display|"
                        "Failed to connect to display).*")

from khepmj.envs.registration import register as _register  # noqa: E402
from khepmj.errors import KhepmjError  # noqa: E402

_register()  # gymnasium.make("khepmj/Khepera-v0") after `import khepmj`

# the face: name -> the module that defines it
_FACE = {
    "World": "khepmj.world",
    "evolve": "khepmj.evolution.api", "load_run": "khepmj.evolution.api", "success_rate": "khepmj.evolution.api",
    "Run": "khepmj.evolution.api", "load_controller": "khepmj.evolution.loader",
    "evaluator_for": "khepmj.sim.from_config", "settings_for": "khepmj.sim.from_config",
    "BatchSimulator": "khepmj.sim", "Jobs": "khepmj.sim", "Outcomes": "khepmj.sim",
    "GENOME_LENGTH": "khepmj.sim.controller",
}

if TYPE_CHECKING:  # what type checkers and editors see
    from khepmj.evolution.api import Run, evolve, load_run, success_rate  # noqa: F401
    from khepmj.evolution.loader import load_controller  # noqa: F401
    from khepmj.sim import BatchSimulator, Jobs, Outcomes  # noqa: F401
    from khepmj.sim.controller import GENOME_LENGTH  # noqa: F401
    from khepmj.sim.from_config import evaluator_for, settings_for  # noqa: F401
    from khepmj.world import World  # noqa: F401


def __getattr__(name: str):
    if name in _FACE:
        value = getattr(importlib.import_module(_FACE[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'khepmj' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_FACE))


__all__ = ["KhepmjError", *_FACE]
__version__ = "0.1.0"
