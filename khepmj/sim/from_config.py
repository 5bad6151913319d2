"""The one place a run's config becomes evaluator settings, so that max_steps, the goal radius,
noise, occlusion and the robot model always come from the config and never from a literal."""

from khepmj.errors import KhepmjError
from khepmj.sim.simulator import BatchSimulator, SimulatorSettings
from khepmj.world.world import World


def settings_for(cfg, arena=None) -> SimulatorSettings:
    """A config.Config's evaluator settings; `arena` tests another layout with the same settings."""
    ev = cfg.evaluation
    arenas = () if arena is not None else tuple(cfg.arenas)
    return SimulatorSettings(str(arena if arena is not None else cfg.arena), ev.max_steps, ev.goal_radius_mm,
                             ev.noise, ev.occlusion, cfg.world.model, arenas=arenas)


def evaluator_for(cfg, world: World | None = None, threads: int | None = None) -> BatchSimulator:
    """The batched evaluator of a config (in `world` when given: its arena and robot model must be the config's)."""
    if world is not None and world.robot_model != cfg.world.model:
        raise KhepmjError(f"the world's robot model is {world.robot_model!r}, the config's world.model "
                          f"{cfg.world.model!r}: build the world with the config's model")
    settings = settings_for(cfg, world.arena_path if world is not None else None)
    return settings.build(threads if threads is not None else cfg.run.threads, world)
