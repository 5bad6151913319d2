"""The Gymnasium id and its registration, without importing MuJoCo: `import khepmj` registers it, so
that `gymnasium.make("khepmj/Khepera-v0")` works with nothing else imported."""

ENV_ID = "khepmj/Khepera-v0"


def register() -> None:
    """Register ENV_ID (and its vector entry point) once; the packaging entry point's target too."""
    import gymnasium as gym

    if ENV_ID not in gym.registry:
        gym.register(ENV_ID, entry_point="khepmj.envs.gym:KheperaGymEnv",
                     vector_entry_point="khepmj.envs.vector:KheperaVectorEnv")
