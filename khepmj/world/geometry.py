"""Plan-view (2D) geometry of an arena's obstacles, in millimetres: their footprints, read off
the compiled model, and the grid of cells the walls enclose.

MuJoCo knows the obstacles as 3D geoms; start points, free space, light occlusion
and rasterised maps only need their footprints on the floor: vertical boxes
(rotated about z) and vertical cylinders or spheres (discs).
"""

from dataclasses import dataclass

import mujoco
import numpy as np

from khepmj.errors import KhepmjError


@dataclass(frozen=True)
class Footprints:
    """Boxes as centre (n,2), half sizes (n,2), yaw (n,); discs as centre (m,2), radius (m,)."""

    box_centre: np.ndarray
    box_half: np.ndarray
    box_yaw: np.ndarray
    box_names: tuple
    disc_centre: np.ndarray
    disc_radius: np.ndarray
    disc_names: tuple

    def distance(self, points) -> np.ndarray:
        """Distance (mm) from each point (..., 2) to the nearest footprint edge; 0 inside."""
        p = np.asarray(points, dtype=float)
        best = np.full(p.shape[:-1], np.inf)
        for c, h, yaw in zip(self.box_centre, self.box_half, self.box_yaw):
            d = p - c
            cs, sn = np.cos(yaw), np.sin(yaw)
            local = np.stack([d[..., 0] * cs + d[..., 1] * sn, -d[..., 0] * sn + d[..., 1] * cs], -1)
            out = np.maximum(np.abs(local) - h, 0.0)
            best = np.minimum(best, np.hypot(out[..., 0], out[..., 1]))
        for c, r in zip(self.disc_centre, self.disc_radius):
            d = p - c
            best = np.minimum(best, np.maximum(np.hypot(d[..., 0], d[..., 1]) - r, 0.0))
        return best

    def nearest(self, point) -> str:
        """Name of the footprint nearest to one point (for error messages)."""
        names = list(self.box_names) + list(self.disc_names)
        dists = [_single(self, i, np.asarray(point, float)) for i in range(len(names))]
        return names[int(np.argmin(dists))] if names else "(none)"

    def segment_blocked(self, a, b) -> np.ndarray:
        """Whether the segment from a (...,2) to b (...,2) crosses any footprint."""
        a = np.asarray(a, float)
        b = np.asarray(b, float)
        blocked = np.zeros(np.broadcast_shapes(a.shape, b.shape)[:-1], dtype=bool)
        for c, h, yaw in zip(self.box_centre, self.box_half, self.box_yaw):
            blocked |= _segment_box(a, b, c, h, yaw)
        for c, r in zip(self.disc_centre, self.disc_radius):
            blocked |= _segment_disc(a, b, c, r)
        return blocked

    def occupancy(self, cell_mm: float, origin_mm, shape, inflate_mm: float = 0.0) -> np.ndarray:
        """Boolean grid (ny, nx): cell centres within inflate_mm of (or inside) a footprint."""
        ny, nx = shape
        xs = origin_mm[0] + (np.arange(nx) + 0.5) * cell_mm
        ys = origin_mm[1] + (np.arange(ny) + 0.5) * cell_mm
        grid = np.stack(np.meshgrid(xs, ys), -1)
        return self.distance(grid) <= inflate_mm


def _single(fp: Footprints, i: int, p: np.ndarray) -> float:
    nb = len(fp.box_names)
    if i < nb:
        sub = Footprints(fp.box_centre[i:i + 1], fp.box_half[i:i + 1], fp.box_yaw[i:i + 1],
                         (), np.zeros((0, 2)), np.zeros(0), ())
    else:
        j = i - nb
        sub = Footprints(np.zeros((0, 2)), np.zeros((0, 2)), np.zeros(0), (),
                         fp.disc_centre[j:j + 1], fp.disc_radius[j:j + 1], ())
    return float(sub.distance(p[None])[0])


def _segment_box(a, b, c, h, yaw):
    # slab test in the box's own frame
    cs, sn = np.cos(yaw), np.sin(yaw)
    rot = np.array([[cs, sn], [-sn, cs]])
    la = (a - c) @ rot.T
    lb = (b - c) @ rot.T
    d = lb - la
    t0 = np.zeros(np.broadcast_shapes(la.shape, lb.shape)[:-1])
    t1 = np.ones_like(t0)
    with np.errstate(divide="ignore", invalid="ignore"):
        for k in range(2):
            inv = 1.0 / d[..., k]
            ta = (-h[k] - la[..., k]) * inv
            tb = (h[k] - la[..., k]) * inv
            lo = np.where(np.isnan(ta), -np.inf, np.minimum(ta, tb))
            hi = np.where(np.isnan(tb), np.inf, np.maximum(ta, tb))
            parallel = d[..., k] == 0
            inside = np.abs(la[..., k]) <= h[k]
            lo = np.where(parallel, np.where(inside, -np.inf, np.inf), lo)
            hi = np.where(parallel, np.where(inside, np.inf, -np.inf), hi)
            t0 = np.maximum(t0, lo)
            t1 = np.minimum(t1, hi)
    return t0 <= t1


def _segment_disc(a, b, c, r):
    d = b - a
    f = a - c
    dd = np.maximum((d * d).sum(-1), 1e-12)
    t = np.clip(-(f * d).sum(-1) / dd, 0.0, 1.0)
    closest = f + t[..., None] * d
    return np.hypot(closest[..., 0], closest[..., 1]) < r


def footprints_of(m, robot_bodies, arena_path) -> Footprints:
    """The footprints of a compiled model's static, colliding geoms (not the robot's, not the floor);
    an obstacle that is not an upright box, cylinder or sphere is refused, naming it."""
    boxes, discs = [], []
    data = mujoco.MjData(m)
    mujoco.mj_kinematics(m, data)  # the static geoms' world poses
    for g in range(m.ngeom):
        if int(m.geom_bodyid[g]) in robot_bodies or m.geom_type[g] == mujoco.mjtGeom.mjGEOM_PLANE:
            continue
        if m.geom_contype[g] == 0 and m.geom_conaffinity[g] == 0:
            continue  # purely visual
        name = m.geom(g).name or f"geom {g}"
        kind = int(m.geom_type[g])
        pos = data.geom_xpos[g][:2].copy()
        mat = data.geom_xmat[g].reshape(3, 3)
        zaxis, yaw = mat[:, 2], float(np.arctan2(mat[1, 0], mat[0, 0]))
        if kind == mujoco.mjtGeom.mjGEOM_SPHERE:
            discs.append((pos, m.geom_size[g][0], name))
            continue
        if kind not in (mujoco.mjtGeom.mjGEOM_BOX, mujoco.mjtGeom.mjGEOM_CYLINDER):
            shape = mujoco.mjtGeom(kind).name.removeprefix("mjGEOM_").lower()
            raise KhepmjError(f"arena file {arena_path}: obstacle '{name}' is a {shape}; "
                              "obstacles must be boxes, cylinders or spheres")
        if abs(zaxis[2]) < 0.999:
            raise KhepmjError(
                f"arena file {arena_path}: obstacle '{name}' is tilted; "
                "boxes and cylinders must stand upright"
            )
        if kind == mujoco.mjtGeom.mjGEOM_BOX:
            boxes.append((pos, m.geom_size[g][:2], yaw, name))
        else:
            discs.append((pos, m.geom_size[g][0], name))
    mm = 1000.0
    return Footprints(
        box_centre=np.array([b[0] for b in boxes]).reshape(-1, 2) * mm,
        box_half=np.array([b[1] for b in boxes]).reshape(-1, 2) * mm,
        box_yaw=np.array([b[2] for b in boxes], dtype=float),
        box_names=tuple(b[3] for b in boxes),
        disc_centre=np.array([d[0] for d in discs]).reshape(-1, 2) * mm,
        disc_radius=np.array([d[1] for d in discs], dtype=float) * mm,
        disc_names=tuple(d[2] for d in discs),
    )


def enclosed_cells(fp: Footprints, arena_path, grid_mm: float):
    """(origin mm, inside (ny, nx)): the grid cells of grid_mm the walls enclose, those not reachable
    from outside the arena."""
    extent = [np.inf, np.inf, -np.inf, -np.inf]
    for c, h in zip(fp.box_centre, fp.box_half):
        r = np.hypot(*h)
        extent = [min(extent[0], c[0] - r), min(extent[1], c[1] - r),
                  max(extent[2], c[0] + r), max(extent[3], c[1] + r)]
    for c, r in zip(fp.disc_centre, fp.disc_radius):
        extent = [min(extent[0], c[0] - r), min(extent[1], c[1] - r),
                  max(extent[2], c[0] + r), max(extent[3], c[1] + r)]
    if not np.isfinite(extent).all():
        raise KhepmjError(f"arena file {arena_path}: has no walls (see arena/README.md)")
    origin = np.array(extent[:2]) - 4 * grid_mm
    shape = (int(np.ceil((extent[3] - origin[1]) / grid_mm)) + 4,
             int(np.ceil((extent[2] - origin[0]) / grid_mm)) + 4)
    # inflated by half a cell diagonal, so that a wall thinner than a cell still closes the grid
    blocked = fp.occupancy(grid_mm, origin, shape, inflate_mm=grid_mm * np.sqrt(0.5))
    outside = _flood(~blocked, (0, 0))
    inside = ~outside  # obstacle interiors count as inside; is_free excludes them by clearance
    if not (inside & ~blocked).any():
        raise KhepmjError(
            f"arena file {arena_path}: the walls do not enclose the robot "
            "(the four walls must close the arena without gaps; see arena/README.md)"
        )
    return origin, inside


def _flood(passable: np.ndarray, seed) -> np.ndarray:
    reached = np.zeros_like(passable)
    reached[seed] = passable[seed]
    while True:
        grown = reached.copy()
        grown[1:] |= reached[:-1]
        grown[:-1] |= reached[1:]
        grown[:, 1:] |= reached[:, :-1]
        grown[:, :-1] |= reached[:, 1:]
        grown &= passable
        if (grown == reached).all():
            return reached
        reached = grown
