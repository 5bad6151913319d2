"""A video frame's trail: the path so far, a line on the floor whose older parts fade into the floor.

Two ways to draw the same line. "geoms" adds one flat opaque box per segment to the MuJoCo
scene (the software rasteriser then spends most of a frame on them). "overlay" renders the
scene without them and paints the line into the picture with numpy: the top-down camera maps
the floor to the picture by a fixed scale and offset, the depth read with the colours hides the
line wherever something stands above the floor (the robot, a wall), and its colours are those a
box of the trail's colour takes under the arena's lights, measured once per view by rendering a
grid of small boxes of the trail's and of the floor's colour.
"""

import mujoco
import numpy as np

TRAILS = ("overlay", "geoms")
TRAIL_POINTS = 400  # a long path is subsampled to this many points
TRAIL_FADE_STEPS = 300.0  # a segment this many steps old has faded most of the way
TRAIL_RGB = np.array([0.15, 0.35, 0.95])  # blue: never mistaken for the green robot
FLOOR_RGB = np.array([0.79, 0.79, 0.77])  # old segments fade into the floor's colour
TRAIL_WIDTH_M = 0.006
TRAIL_Z_M = 0.001  # the boxes' centre height: above the start mark, far below the robot
HIDDEN_ABOVE_M = 0.005  # what stands higher than this above the floor hides the line
PROBES = 13  # a grid of PROBES x PROBES boxes measures the lit colours over the picture
PROBE_Z_M = 0.1  # above the walls, where nothing covers the probes; lit as on the floor


def segments(path: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The trail's points (n, 2) in metres (path subsampled to TRAIL_POINTS) and each segment's
    freshness (n - 1,): 1 for the newest, down to 0.35 for the oldest."""
    pick = np.unique(np.linspace(0, len(path) - 1, min(len(path), TRAIL_POINTS)).round().astype(int))
    age = (len(path) - 1) - pick[1:]
    return path[pick, :2] / 1000.0, 0.35 + 0.65 * np.exp(-age / TRAIL_FADE_STEPS)


def add_box(scene: mujoco.MjvScene, centre, half_size, yaw: float, rgb, kind=mujoco.mjtGeom.mjGEOM_BOX) -> bool:
    """One upright box (or another kind of geom) into the scene; False when the scene is full."""
    if scene.ngeom >= scene.maxgeom:
        return False
    scene.ngeom += 1
    c, s = np.cos(yaw), np.sin(yaw)
    mujoco.mjv_initGeom(scene.geoms[scene.ngeom - 1], kind, np.asarray(half_size, float),
                        np.asarray(centre, float), np.array([c, -s, 0, s, c, 0, 0, 0, 1.0]),
                        np.array([*rgb, 1.0], np.float32))
    return True


def add_geoms(scene: mujoco.MjvScene, path: np.ndarray) -> None:
    """The path as flat boxes on the floor, older segments paler.

    Opaque boxes fading into the floor colour: transparent geoms or capsules cost
    the software renderer many times more, and transparent ones cover the robot.
    """
    if len(path) < 2:
        return
    points, fresh = segments(path)
    colours = fresh[:, None] * TRAIL_RGB + (1 - fresh[:, None]) * FLOOR_RGB
    delta = points[1:] - points[:-1]
    length = np.hypot(delta[:, 0], delta[:, 1])
    angle = np.arctan2(delta[:, 1], delta[:, 0])
    for mid, half_len, yaw, rgb in zip((points[:-1] + points[1:]) / 2, length / 2, angle, colours):
        # each a little longer than its segment so that corners join
        size = (half_len + TRAIL_WIDTH_M / 2, TRAIL_WIDTH_M / 2, 0.0005)
        if not add_box(scene, (*mid, TRAIL_Z_M), size, yaw, rgb):
            return


def render_with_depth(renderer: mujoco.Renderer) -> tuple[np.ndarray, np.ndarray]:
    """The scene's colours (H, W, 3) uint8 and raw depth buffer (H, W) from one render: Renderer.render
    reads one or the other, so this renders through its context (mujoco is pinned in pyproject.toml)."""
    rgb = np.empty((renderer.height, renderer.width, 3), np.uint8)
    depth = np.empty((renderer.height, renderer.width), np.float32)
    if renderer._gl_context:
        renderer._gl_context.make_current()
    mujoco.mjr_render(renderer._rect, renderer.scene, renderer._mjr_context)
    mujoco.mjr_readPixels(rgb, depth, renderer._rect, renderer._mjr_context)
    return np.flipud(rgb).copy(), np.flipud(depth)  # GL's first row is the bottom one


class Overlay:
    """Paints the trail into frames of one top-down view: its scale, lit colours and depth threshold."""

    def __init__(self, view):
        r, cam = view.renderer, view.camera
        self.height, self.width = r.height, r.width
        self.distance, self.centre = cam.distance, np.array(cam.lookat[:2])
        self.focal = (r.height / 2) / np.tan(np.radians(view.world.model.vis.global_.fovy) / 2)
        width = self.pixels(TRAIL_WIDTH_M, TRAIL_Z_M)
        self.cover = min(1.0, width)
        radius = max(0.5, width / 2)
        dx, dy = np.meshgrid(np.arange(-int(radius), int(radius) + 1), np.arange(-int(radius), int(radius) + 1))
        disc = dx ** 2 + dy ** 2 <= radius ** 2
        self.stamp = dx[disc], dy[disc]  # the pixels a point of the line covers
        self._calibrate(view)

    def pixels(self, metres: float, z: float) -> float:
        """A length on a level at height z, in pixels."""
        return metres * self.focal / (self.distance - z)

    def project(self, xy_m: np.ndarray, z: float) -> np.ndarray:
        """Points (n, 2) in metres at height z -> (column, row) in pixels, 0 at the top-left corner."""
        scale = self.focal / (self.distance - z)
        return np.column_stack([self.width / 2 + (xy_m[:, 0] - self.centre[0]) * scale,
                                self.height / 2 - (xy_m[:, 1] - self.centre[1]) * scale])

    def unproject(self, cols: np.ndarray, rows: np.ndarray, z: float) -> np.ndarray:
        """Pixel positions (column, row) -> points (n, 2) in metres at height z."""
        scale = self.focal / (self.distance - z)
        return np.column_stack([self.centre[0] + (cols - self.width / 2) / scale,
                                self.centre[1] - (rows - self.height / 2) / scale])

    def _calibrate(self, view) -> None:
        """Per pixel, the colours a small box of the trail's and of the floor's rgb takes there (MuJoCo
        lights a box at its corners, and the highlights move with the angle of view), sampled on a
        grid of boxes above the walls and interpolated; and the raw depth of a level HIDDEN_ABOVE_M
        above the floor (raw depth is monotonic in height, whichever way the buffer counts)."""
        world, renderer = view.world, view.renderer
        cells = world.free_cells() / 1000.0
        # two points of free floor far from every lamp's ball and from each other: a level on one, the floor at
        # the other
        gap = np.hypot(*(cells[:, None] - np.atleast_2d(world.lamps_mm)[None] / 1000.0).transpose(2, 0, 1)).min(1)
        spot = cells[np.argmax(gap)]
        floor = cells[np.argmax(np.minimum(gap, np.hypot(*(cells - spot).T)))]
        view.pose(-1e5, -1e5, 0.0)  # the robot out of sight

        def shot(boxes):
            renderer.update_scene(view.data, view.camera)
            for centre, half, rgb in boxes:
                add_box(renderer.scene, centre, half, 0.0, rgb)
            return render_with_depth(renderer)

        level = max(0.006, 2 / self.pixels(1.0, HIDDEN_ABOVE_M))  # 4 pixels wide or more
        depth = shot([((*spot, HIDDEN_ABOVE_M / 2), (level, level, HIDDEN_ABOVE_M / 2), FLOOR_RGB)])[1]
        self.threshold = depth[self._pixel(spot, HIDDEN_ABOVE_M)]
        self.floor_side = np.sign(depth[self._pixel(floor, 0.0)] - self.threshold)
        rows, cols = (np.linspace(2, n - 3, PROBES).astype(int) for n in (self.height, self.width))
        grid = self.unproject(*(a.ravel() + 0.5 for a in np.meshgrid(cols, rows)), PROBE_Z_M)
        half = max(0.003, 2 / self.pixels(1.0, PROBE_Z_M))
        # linear interpolation between the probes' pixels (rows, columns), constant beyond them
        along_rows = np.stack([np.interp(np.arange(self.height), rows, e) for e in np.eye(PROBES)], 1)
        along_cols = np.stack([np.interp(np.arange(self.width), cols, e) for e in np.eye(PROBES)], 1)
        maps = []
        for rgb in (TRAIL_RGB, FLOOR_RGB):
            colours = shot([((x, y, PROBE_Z_M), (half, half, 0.0005), rgb) for x, y in grid])[0]
            probes = colours[rows][:, cols].astype(np.float32)
            across = np.tensordot(along_rows, probes, axes=(1, 0))  # (H, PROBES, 3)
            maps.append(np.tensordot(across, along_cols, axes=(1, 1)).transpose(0, 2, 1))  # (H, W, 3)
        self.floor_map, self.fade_map = maps[1], maps[0] - maps[1]

    def _pixel(self, xy_m, z: float) -> tuple[int, int]:
        col, row = self.project(np.atleast_2d(xy_m), z)[0]
        return int(np.clip(row, 0, self.height - 1)), int(np.clip(col, 0, self.width - 1))

    def draw(self, rgb: np.ndarray, depth: np.ndarray, path: np.ndarray) -> np.ndarray:
        """The trail of `path` (mm) painted into rgb where the floor shows; rgb returned."""
        if len(path) < 2:
            return rgb
        points, fresh = segments(path)
        uv = self.project(points, TRAIL_Z_M)
        delta = uv[1:] - uv[:-1]
        # samples every half pixel along each segment, each stamped with the line's width
        counts = np.ceil(np.hypot(delta[:, 0], delta[:, 1]) * 2).astype(int) + 2
        seg = np.repeat(np.arange(len(delta)), counts)
        first = np.repeat(np.cumsum(counts) - counts, counts)
        t = (np.arange(len(seg)) - first) / np.repeat(counts - 1, counts)
        at = uv[seg] + t[:, None] * delta[seg]
        cols = (np.floor(at[:, 0])[:, None] + self.stamp[0]).ravel().astype(int)
        rows = (np.floor(at[:, 1])[:, None] + self.stamp[1]).ravel().astype(int)
        which = np.repeat(seg, len(self.stamp[0]))
        keep = (cols >= 0) & (cols < self.width) & (rows >= 0) & (rows < self.height)
        rows, cols, which = rows[keep], cols[keep], which[keep]
        keep = np.sign(depth[rows, cols] - self.threshold) == self.floor_side  # the floor shows there
        rows, cols, which = rows[keep], cols[keep], which[keep]
        colour = self.floor_map[rows, cols] + fresh[which, None] * self.fade_map[rows, cols]
        if self.cover < 1:  # a line thinner than a pixel tints it
            colour = self.cover * colour + (1 - self.cover) * rgb[rows, cols]
        rgb[rows, cols] = np.rint(colour).astype(np.uint8)  # later (fresher) segments on top
        return rgb
