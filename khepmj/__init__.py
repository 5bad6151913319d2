"""khepmj: Sakamoto and Zhao's co-evolution of Khepera controllers, on MuJoCo."""

import warnings

# dm_control's import starts GLFW, which warns on every machine without a display (or with one it
# cannot open): before any import of it. khepmj renders off-screen without GLFW (khepmj.viz.gl), and
# the viewer says why it cannot open a window in its own words (khepmj.viz.viewer.display_problem)
warnings.filterwarnings("ignore", message=".*(DISPLAY environment variable|Failed to open display|"
                        "Failed to connect to display).*")

from khepmj.errors import KhepmjError  # noqa: E402
from khepmj.sim.controller import GENOME_LENGTH  # noqa: E402
from khepmj.sim.simulator import BatchSimulator, Jobs, Outcomes  # noqa: E402
from khepmj.world.world import World  # noqa: E402

__all__ = ["KhepmjError", "World", "BatchSimulator", "Jobs", "Outcomes", "GENOME_LENGTH"]
__version__ = "0.1.0"
