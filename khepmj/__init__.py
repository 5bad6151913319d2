"""khepmj: Sakamoto and Zhao's co-evolution of Khepera controllers, on MuJoCo."""

import warnings

# dm_control imports glfw, which warns on every machine without a display: before any import of it
warnings.filterwarnings("ignore", message=".*DISPLAY environment variable.*")

from khepmj.errors import KhepmjError  # noqa: E402
from khepmj.sim.controller import GENOME_LENGTH  # noqa: E402
from khepmj.sim.simulator import BatchSimulator, Jobs, Outcomes  # noqa: E402
from khepmj.world.world import World  # noqa: E402

__all__ = ["KhepmjError", "World", "BatchSimulator", "Jobs", "Outcomes", "GENOME_LENGTH"]
__version__ = "0.1.0"
