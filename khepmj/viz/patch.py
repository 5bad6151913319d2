"""Frames of a fixed camera in which only the robot moves: a still picture of the scene without the
robot, rendered once, and per frame only the few pixels around the robot.

Why: on Mesa's software rasteriser (llvmpipe, EGL without a GPU) a multisampled render costs
several milliseconds even for a small square and about 10 for a whole 480x480 frame, while a square
rendered without multisampling costs under one (research/render_costs.py, docs/RENDER.md). So the
still is rendered with the
model's multisampling (`vis.quality.offsamples`), as every frame was before, and each frame renders
a square around the robot with the whole view's projection cut down to the square's pixels (an
off-axis frustum, `mjvGLCamera.frustum_*`), at SUPERSAMPLE x SUPERSAMPLE samples a pixel, no
multisampling. A pixel of the square is taken (the mean of its samples) where one of its samples lies
nearer the camera than the still's depth there by more than NEARER_M (the robot shows there); every
other pixel stays the still's, so the floor, walls and lamp are the still's pixels exactly.
"""

import mujoco
import numpy as np

from khepmj.viz.trail import render_with_depth

SUPERSAMPLE = 2  # 2 x 2 samples a pixel of the robot's square, in place of the 4 multisamples
NEARER_M = 0.002  # a sample this much nearer the camera than the still's is the robot's
MARGIN_PX = 2
# the square's size is measured at these headings: a half turn mirrors the robot's spheres, and their box keeps its size
HEADINGS = np.radians(np.arange(0.0, 180.0, 22.5))


class RobotPatch:
    """The robot's square of one view: `frame(still, decorate)` is the still with the robot drawn in."""

    def __init__(self, renderer: mujoco.Renderer, model: mujoco.MjModel, data: mujoco.MjData,
                 camera: mujoco.MjvCamera, robot_geoms, places_mm, pose):
        """renderer: the view's (its size, and the fall-back for a frame whose square does not fit);
        robot_geoms: the geoms that move; places_mm: (n, 2) robot positions the square must fit at
        (the free cells; a frame whose robot does not fit is rendered whole); pose(x_mm, y_mm,
        heading): the robot there, its kinematics done."""
        self.full, self.model, self.data, self.camera = renderer, model, data, camera
        self.width, self.height = renderer.width, renderer.height
        self.geoms = np.asarray(sorted(robot_geoms), dtype=int)
        renderer.update_scene(data, camera)  # the camera stands still: its projection, once
        self.cam = mujoco.mjv_averageCamera(*renderer.scene.camera)  # the mono camera mjr_render draws with
        self.nearer = self._nearer_raw()
        sizes = []
        for x, y in _spread(np.asarray(places_mm, dtype=float)):
            for heading in HEADINGS:  # the bounding spheres turn with the robot, and so their box
                pose(x, y, heading)
                left, top, right, bottom = self._box()
                sizes.append(max(right - left, bottom - top))
        self.size = int(np.ceil(max(sizes))) + 2 * MARGIN_PX
        self.renderer = None
        if self.size < min(self.width, self.height):  # else a frame is cheaper rendered whole
            vis, s = model.vis, SUPERSAMPLE
            saved = vis.quality.offsamples
            vis.global_.offwidth = max(vis.global_.offwidth, self.size * s)
            vis.global_.offheight = max(vis.global_.offheight, self.size * s)
            vis.quality.offsamples = 0  # a context takes its samples from the model when it is made
            try:
                self.renderer = mujoco.Renderer(model, self.size * s, self.size * s)
            finally:
                vis.quality.offsamples = saved

    def frame(self, still: tuple[np.ndarray, np.ndarray], decorate) -> tuple[np.ndarray, np.ndarray]:
        """(rgb, depth) of the view with the robot where data has it: the still's (rgb, depth) with
        the robot's square rendered into a copy. decorate(scene) adds the geoms the still has
        beyond the model's (it ran on the still's scene too)."""
        left, top, right, bottom = self._box()
        if self.renderer is None or max(right - left, bottom - top) > self.size - 2 * MARGIN_PX:
            self.full.update_scene(self.data, self.camera)  # the robot where no square was measured
            decorate(self.full.scene)
            return render_with_depth(self.full)
        n, s = self.size, SUPERSAMPLE
        col = int(np.clip(np.floor((left + right - n) / 2), 0, self.width - n))
        row = int(np.clip(np.floor((top + bottom - n) / 2), 0, self.height - n))
        self.renderer.update_scene(self.data, self.camera)
        decorate(self.renderer.scene)
        for cam in self.renderer.scene.camera:
            _cut_frustum(cam, self.width, self.height, col, row, n)
        rgb, depth = render_with_depth(self.renderer)
        rgb = rgb.reshape(n, s, n, s, 3).transpose(0, 2, 1, 3, 4).reshape(n, n, s * s, 3)
        depth = depth.reshape(n, s, n, s).transpose(0, 2, 1, 3).reshape(n, n, s * s)
        still_rgb, still_depth = (a.copy() for a in still)
        window = np.s_[row:row + n, col:col + n]
        away = np.abs(depth - still_depth[window][..., None])
        samples = (away > self.nearer).sum(axis=-1)  # of the robot, in each pixel
        robot = samples > 0
        still_rgb[window][robot] = np.rint(rgb[robot].mean(axis=1)).astype(np.uint8)
        # a pixel at least half the robot's takes the robot's depth (the sample farthest from the still's),
        # which hides the trail there; at its edge the floor's stays, as a multisampled depth keeps one sample
        covered = 2 * samples >= s * s
        nearest = np.take_along_axis(depth, away.argmax(axis=-1)[..., None], axis=-1)[..., 0]
        still_depth[window][covered] = nearest[covered]
        return still_rgb, still_depth

    def _box(self) -> tuple[float, float, float, float]:
        """The pixels (left, top, right, bottom) that the robot's geoms' bounding spheres cover."""
        centres = self.data.geom_xpos[self.geoms]
        radii = self.model.geom_rbound[self.geoms][:, None]
        corners = (centres[:, None, :] + radii[:, None] * _CUBE[None]).reshape(-1, 3)
        cols, rows = self._project(corners)
        return cols.min(), rows.min(), cols.max(), rows.max()

    def _project(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """World points (n, 3) -> (columns, rows) in pixels of the view, 0 at the top-left corner."""
        cam = self.cam
        forward, up = np.asarray(cam.forward), np.asarray(cam.up)
        right = np.cross(forward, up)
        rel = points - np.asarray(cam.pos)
        ahead = rel @ forward
        x, y = rel @ right * cam.frustum_near / ahead, rel @ up * cam.frustum_near / ahead
        half = cam.frustum_width or 0.5 * (cam.frustum_top - cam.frustum_bottom) * self.width / self.height
        cols = (x - (cam.frustum_center - half)) / (2 * half) * self.width
        rows = (cam.frustum_top - y) / (cam.frustum_top - cam.frustum_bottom) * self.height
        return cols, rows

    def _nearer_raw(self) -> float:
        """NEARER_M in the depth buffer's units at the camera's distance: about near / distance**2 a
        metre, whichever way the buffer counts (near to far, or far to near)."""
        cam = self.cam
        distance = float(np.asarray(cam.forward) @ (np.asarray(self.camera.lookat) - np.asarray(cam.pos)))
        return NEARER_M * cam.frustum_near / distance ** 2


def _spread(places: np.ndarray, n: int = 256) -> np.ndarray:
    """About n of the places, evenly through them, and the outermost ones in eight directions (the
    robot looks largest where the camera sees it most from the side)."""
    extremes = [f(places @ d) for d in ((1, 0), (0, 1), (1, 1), (1, -1)) for f in (np.argmin, np.argmax)]
    return places[np.union1d(np.linspace(0, len(places) - 1, min(n, len(places))).astype(int), extremes)]


_CUBE = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=float)


def _cut_frustum(cam: mujoco.MjvGLCamera, width: int, height: int, col: int, row: int, n: int) -> None:
    """cam's frustum (of a width x height picture) cut down to the n x n pixels from (col, row)."""
    top, bottom = cam.frustum_top, cam.frustum_bottom
    half = cam.frustum_width or 0.5 * (top - bottom) * width / height
    left = cam.frustum_center - half + 2 * half * col / width
    span = 2 * half * n / width
    cam.frustum_center = left + span / 2
    cam.frustum_width = span / 2  # mjr_render reads it as the half width
    cam.frustum_top = top - (top - bottom) * row / height
    cam.frustum_bottom = cam.frustum_top - (top - bottom) * n / height
