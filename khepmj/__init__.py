"""khepmj: Sakamoto and Zhao's co-evolution of Khepera controllers, on MuJoCo."""

from khepmj.errors import KhepmjError
from khepmj.world import World
from khepmj.simulator import BatchSimulator, Jobs, Outcomes
from khepmj.controller import GENOME_LENGTH

__all__ = ["KhepmjError", "World", "BatchSimulator", "Jobs", "Outcomes", "GENOME_LENGTH"]
__version__ = "0.1.0"
