"""The paper's controller: a 17-17-2 MLP whose two outputs pick one of four actions.

Inputs (17): 8 IR counts / 1023 (0 nothing, 1 touching), 8 light readings as
(500 - light) / 450 (0 dark, 1 facing a lamp close up), and a bias of 1.
Hidden: 17 sigmoid units fed by the 17 inputs. Outputs: 2 sigmoid units fed by
the 17 hidden units. A genome is the flat vector [W_in (17 x 17, input-major),
W_out (17 x 2, hidden-major)]: GENOME_LENGTH = 323 weights; the paper's single
bias input is the only bias.
The evaluator's native loop (khepmj/sim/closed_loop.c) mirrors this module: change both
(tests/test_simulator.py checks that both give the same outcomes and paths, bit for bit).
"""

import numpy as np

from khepmj.errors import KhepmjError
from khepmj.world import motion

N_INPUTS = 17
N_HIDDEN = 17
N_OUTPUTS = 2
GENOME_LENGTH = N_INPUTS * N_HIDDEN + N_HIDDEN * N_OUTPUTS


def check_genomes(genomes) -> np.ndarray:
    """Genomes as a (G, GENOME_LENGTH) float array, or a clear error."""
    g = np.asarray(genomes, dtype=float)
    if g.ndim == 1:
        g = g[None]
    if g.ndim != 2 or g.shape[1] != GENOME_LENGTH:
        raise KhepmjError(
            f"a genome must have {GENOME_LENGTH} weights (17x17 input->hidden + 17x2 "
            f"hidden->output); got shape {tuple(np.shape(genomes))}"
        )
    if not np.isfinite(g).all():
        raise KhepmjError("genome weights must be finite numbers")
    return g


def split(genomes: np.ndarray):
    """(W_in (G, 17, 17), W_out (G, 17, 2)) views of flat genomes."""
    cut = N_INPUTS * N_HIDDEN
    return (genomes[:, :cut].reshape(-1, N_INPUTS, N_HIDDEN),
            genomes[:, cut:].reshape(-1, N_HIDDEN, N_OUTPUTS))


def inputs(ir: np.ndarray, light: np.ndarray) -> np.ndarray:
    """The 17 network inputs (B, 17) from IR counts and light readings (each (B, 8))."""
    bias = np.ones((ir.shape[0], 1))
    return np.concatenate([ir / 1023.0, (500.0 - light) / 450.0, bias], axis=1)


def _sigmoid(z):
    return 1.0 / (1.0 + np.exp(-z))


def outputs(w_in: np.ndarray, w_out: np.ndarray, x: np.ndarray) -> np.ndarray:
    """The two outputs (B, 2) for one row of weights per robot.

    A stacked matmul computes every robot as its own (1 x 17) @ (17 x n) product, the same
    kernel whatever the batch, so a robot's numbers never depend on its batch
    (tests/test_simulator.py checks it); it is 8x faster than multiply-and-sum.
    """
    hidden = _sigmoid(np.matmul(x[:, None, :], w_in)[:, 0])
    return _sigmoid(np.matmul(hidden[:, None, :], w_out)[:, 0])


# (first high, second high) as 2 * first + second -> action
_ACTION_OF = np.array([motion.BACK, motion.TURN_LEFT, motion.TURN_RIGHT, motion.FORWARD])


def actions(out: np.ndarray) -> np.ndarray:
    """The paper's four actions from the two outputs and 0.5 (output above 0.5 = 'high').

    both high: forward; both low: back; first high, second low: turn right;
    first low, second high: turn left.
    """
    high = out > 0.5
    return _ACTION_OF[high[:, 0].astype(np.int64) * 2 + high[:, 1]]


def wheel_speeds(action: np.ndarray, motor_u: np.ndarray | None) -> np.ndarray:
    """Wheel angular velocity targets (B, 2) in rad/s, (left, right).

    Motor noise as Khepera Simulator 2.0's: one factor a step scales the whole command,
    U[0.9, 1.1] for a translation (forward, back) and for a turn the mean of the two
    U[0.95, 1.05] that simulator draws for the two halves of its turn (motor_u: (B, 2)).
    """
    speeds = np.asarray(motion.ACTION_WHEELS)[action] * motion.WHEEL_SPEED_RAD_S
    if motor_u is not None:
        turn = (action == motion.TURN_RIGHT) | (action == motion.TURN_LEFT)
        factor = np.where(turn, 0.95 + 0.05 * (motor_u[:, 0] + motor_u[:, 1]), 0.9 + 0.2 * motor_u[:, 0])
        speeds = speeds * factor[:, None]
    return speeds
