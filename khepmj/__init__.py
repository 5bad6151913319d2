"""khepmj: Sakamoto and Zhao's co-evolution of Khepera controllers, on MuJoCo."""

from khepmj.controller import GENOME_LENGTH
from khepmj.errors import KhepmjError
from khepmj.simulator import BatchSimulator, Jobs, Outcomes
from khepmj.world import World

__all__ = ["KhepmjError", "World", "BatchSimulator", "Jobs", "Outcomes", "GENOME_LENGTH"]
__version__ = "0.1.0"
