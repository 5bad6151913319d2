"""The Khepera Simulator 2.0 sensor models on MuJoCo readings (see docs/MODEL.md).

IR proximity: counts 0..1023 from the rangefinder distance of each sensor, through the
step curve that simulator's three rays of five sample points give for a wall square to
the sensor (derived below from its table: 1023 out to 30 mm, then 770, 280, 40, and
nothing beyond 58 mm). Ambient light: 500 in the dark, minus
cos(1.5 * angle) * (250 - d) / 250 * 450 for every lamp within 250 mm and 60 degrees of
the sensor axis, clamped at 50. Noise as in that simulator.
The evaluator's native loop (khepmj/sim/closed_loop.c) mirrors this module: change both
(tests/test_simulator.py checks that both give the same outcomes and paths, bit for bit).
"""

import numpy as np

from khepmj.world import noise

IR_MAX = 1023.0
# Khepera Simulator 2.0's IR rays: (distance ahead of the sensor in mm, counts) of the five
# sample points of the centre ray and of each of its two side rays (the reference table)
IR_CENTRE_RAY = ((12.0, 900.0), (20.0, 750.0), (32.0, 650.0), (44.0, 160.0), (58.0, 40.0))
IR_SIDE_RAY = ((6.0, 1023.0), (11.0, 800.0), (19.0, 600.0), (30.0, 400.0), (44.0, 60.0))


def wall_curve(centre=IR_CENTRE_RAY, side=IR_SIDE_RAY, clip=IR_MAX):
    """The simulator's reading of a wall square to the sensor at distance d, as steps.

    Each ray contributes the value of its first sample point that lies in the wall (the
    nearest point at or beyond d); centre + 2 x side, clipped. Returns (edges mm, counts):
    counts[i] for edges[i - 1] < d <= edges[i] (counts[0] for d <= edges[0]; the last
    count, 0, beyond the last edge).
    """
    def first(ray, d):
        return next((v for at, v in ray if at >= d), 0.0)

    edges = sorted({at for at, _ in centre + side})
    counts = [min(first(centre, d) + 2 * first(side, d), clip) for d in edges] + [0.0]
    # merge equal neighbouring steps: an edge is kept only where the reading changes
    keep = [i for i in range(len(edges)) if counts[i] != counts[i + 1]]
    return np.array([edges[i] for i in keep]), np.array([counts[i] for i in keep] + [0.0])


IR_EDGES_MM, IR_COUNTS = wall_curve()
IR_RANGE_MM = float(IR_EDGES_MM[-1])  # 58: beyond the last sample point nothing is sensed
IR_DARK_MAX = 6  # "nothing sensed" reads as a random 0..6

LIGHT_DARK = 500.0
LIGHT_MIN = 50.0
LIGHT_RANGE_MM = 250.0
LIGHT_HALF_ANGLE = np.deg2rad(60.0)
LIGHT_DEPTH = 450.0
SENSOR_REACH_MM = 30.0  # every sensor sits within 26 mm of the robot's centre


def ir_counts(distance_mm: np.ndarray, u: np.ndarray | None) -> np.ndarray:
    """IR readings (B, 8) from rangefinder distances in mm (negative: nothing within cutoff).

    u: uniforms (B, 8) in [0, 1) for the noise, or None for the noise-free curve.
    """
    d = np.asarray(distance_mm, dtype=float)
    sensed = (d >= 0.0) & (d <= IR_RANGE_MM)
    counts = IR_COUNTS[np.searchsorted(IR_EDGES_MM, np.where(sensed, d, np.inf), side="left")]
    if u is None:
        return np.where(sensed, counts, 0.0)
    noisy = np.minimum(counts * (0.9 + 0.2 * u), IR_MAX)
    dark = np.floor(u * (IR_DARK_MAX + 1))
    return np.where(sensed & (counts > 0.0), noisy, dark)


def sensor_poses(x_mm, y_mm, heading, sensor_pos_mm, sensor_angle):
    """Sensor positions (B, 8, 2) in mm and facing angles (B, 8) in the arena frame."""
    c, s = np.cos(heading)[:, None], np.sin(heading)[:, None]
    px = x_mm[:, None] + c * sensor_pos_mm[None, :, 0] - s * sensor_pos_mm[None, :, 1]
    py = y_mm[:, None] + s * sensor_pos_mm[None, :, 0] + c * sensor_pos_mm[None, :, 1]
    return np.stack([px, py], -1), heading[:, None] + sensor_angle[None, :]


def light_readings(sensor_xy, sensor_dir, lamps_mm, u, visible=None) -> np.ndarray:
    """Ambient light (B, 8); lamps_mm (L, 2), or (B, L, 2) for each robot's own lamps;
    visible: optional (B, 8, L) occlusion mask."""
    lamps = lamps_mm[None, None, :, :] if lamps_mm.ndim == 2 else lamps_mm[:, None, :, :]
    delta = lamps - sensor_xy[:, :, None, :]
    d = np.hypot(delta[..., 0], delta[..., 1])
    angle = np.arctan2(delta[..., 1], delta[..., 0]) - sensor_dir[:, :, None]
    angle = (angle + np.pi) % (2 * np.pi) - np.pi
    lit = (d < LIGHT_RANGE_MM) & (np.abs(angle) < LIGHT_HALF_ANGLE)
    if visible is not None:
        lit &= visible
    dim = np.where(lit, np.cos(1.5 * angle) * (LIGHT_RANGE_MM - d) / LIGHT_RANGE_MM * LIGHT_DEPTH, 0.0)
    light = np.maximum(LIGHT_DARK - dim.sum(-1), LIGHT_MIN)
    if u is None:
        return light
    return light * (0.95 + 0.1 * u)


def job_lamps(world, goals_mm: np.ndarray) -> np.ndarray:
    """Each job's lamps (B, L, 2): the world's, with the goal lamp (the first) at the job's goal."""
    lamps = np.repeat(world.lamps_mm[None], len(goals_mm), axis=0)
    lamps[:, 0] = goals_mm
    return lamps


def read(state_ir_m, x_mm, y_mm, heading, world, keys, step, occlusion=False, noisy=True, lamps_mm=None):
    """All 16 readings for a batch: (ir (B, 8), light (B, 8), motor uniforms (B, 2) or None).

    lamps_mm: (B, L, 2) each robot's own lamps (job_lamps), or None for the world's."""
    u = noise.uniform(keys, step) if noisy else None
    ir = ir_counts(state_ir_m * 1000.0, None if u is None else u[:, noise.IR_CHANNELS])
    light = np.full(ir.shape, LIGHT_DARK)
    lamps = world.lamps_mm[None] if lamps_mm is None else lamps_mm
    # most robots are far from every lamp most of the time: only the near ones need the geometry
    gap = np.hypot(x_mm[:, None] - lamps[:, :, 0], y_mm[:, None] - lamps[:, :, 1])
    near = np.nonzero((gap < LIGHT_RANGE_MM + SENSOR_REACH_MM).any(axis=1))[0]
    if len(near):
        xy, direction = sensor_poses(x_mm[near], y_mm[near], heading[near], world.sensor_pos_mm,
                                     world.sensor_angle)
        near_lamps = world.lamps_mm if lamps_mm is None else lamps_mm[near]
        visible = None
        if occlusion:
            to = near_lamps[None, None] if lamps_mm is None else near_lamps[:, None]
            visible = ~world.footprints.segment_blocked(xy[:, :, None, :], to)
        light[near] = light_readings(xy, direction, near_lamps, None, visible)
    if u is not None:
        light = light * (0.95 + 0.1 * u[:, noise.LIGHT_CHANNELS])
    return ir, light, None if u is None else u[:, noise.MOTOR_CHANNELS]
