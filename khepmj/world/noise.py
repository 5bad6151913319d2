"""Counter-based noise: a job's noise depends only on its seed, the step and the channel.

A stateful generator per robot would tie the numbers to the order in which robots
are stepped; hashing (seed, step, channel) with SplitMix64 gives every job the
same stream alone, in any batch, on any thread count or backend, and costs a few
vectorised integer operations per step for the whole batch.
"""

import numpy as np

_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)

# channels drawn per control step
IR_CHANNELS = slice(0, 8)
LIGHT_CHANNELS = slice(8, 16)
MOTOR_CHANNELS = slice(16, 18)
N_CHANNELS = 18


def _mix(z: np.ndarray) -> np.ndarray:
    z = (z ^ (z >> np.uint64(30))) * _M1
    z = (z ^ (z >> np.uint64(27))) * _M2
    return z ^ (z >> np.uint64(31))


def job_keys(noise_seeds) -> np.ndarray:
    """One 64-bit key per job from its (non-negative integer) noise seed."""
    seeds = np.asarray(noise_seeds, dtype=np.uint64)
    return _mix(seeds * _GOLDEN + _GOLDEN)


def uniform(keys: np.ndarray, step: np.ndarray) -> np.ndarray:
    """(B, N_CHANNELS) uniforms in [0, 1) for jobs with `keys` at control `step` (each (B,))."""
    counter = np.asarray(step, dtype=np.uint64)[:, None] * np.uint64(N_CHANNELS)
    counter = counter + np.arange(N_CHANNELS, dtype=np.uint64)[None, :]
    z = _mix(keys[:, None] + (counter + np.uint64(1)) * _GOLDEN)
    return (z >> np.uint64(11)).astype(np.float64) * (1.0 / 9007199254740992.0)


def derive_seed(*keys: int) -> int:
    """A 63-bit seed from integer keys (run seed, generation, role, index...), order-sensitive."""
    return int(np.random.SeedSequence([int(k) for k in keys]).generate_state(1, np.uint64)[0] >> np.uint64(1))
