"""The world: the Khepera (models/) attached to an arena (arena/), its plan-view geometry, the sensor
models, motion calibration, counter-based noise and the Khepera Simulator 2.0 world importer.
Knows nothing of controllers or evolution."""

from khepmj.world.world import DEFAULT_MODEL, ROBOT_MODELS, World, arena_ref, resolve_arena

__all__ = ["DEFAULT_MODEL", "ROBOT_MODELS", "World", "arena_ref", "resolve_arena"]
