"""What one off-screen MuJoCo render costs on this machine's OpenGL, by size and multisampling: the
measurement behind khepmj/viz/patch.py (a still of the arena, and only the robot's square per frame).

  python research/render_costs.py [--frames 20] [--json docs/data/performance/render-costs.json]

For each picture size (a square of 64 pixels, as the robot's square is at 480x480 supersampled, and
480x480) and each number of multisamples (the model's 4, and 0), a renderer of the paper arena at
the size, the robot posed at the centre: the median milliseconds of mjr_render (which queues the
drawing) and of mjr_readPixels (where Mesa's llvmpipe draws, resolves the samples and copies), the
colours alone and the colours with depth.
"""

import datetime
import json
import os
import sys
import time

import mujoco
import numpy as np

from khepmj.cli import common as cli
from khepmj.viz import gl, render
from khepmj.world.world import World


def _renderer(model: mujoco.MjModel, size: int, samples: int) -> mujoco.Renderer:
    vis = model.vis
    saved = vis.global_.offwidth, vis.global_.offheight, vis.quality.offsamples
    vis.global_.offwidth = vis.global_.offheight = size  # a buffer of the picture's size
    vis.quality.offsamples = samples
    try:
        return mujoco.Renderer(model, size, size)
    finally:
        vis.global_.offwidth, vis.global_.offheight, vis.quality.offsamples = saved


def main() -> int:
    p = cli.Parser(description=__doc__)
    p.add_argument("--frames", type=int, default=20)
    cli.json_output(p, "also write the figures here")
    args = p.parse_args()
    cli.refuse_existing([("--json", args.json)], args.force)  # before the work, not after
    backend = gl.choose()
    world = World("paper")
    view = render.TopDownView(world, (480, 480), patch=False)  # its data and top-down camera
    view.pose(500.0, 500.0, 0.3)
    load = os.getloadavg()
    rows = []
    for size in (64, 480):
        for samples in (world.render_model.vis.quality.offsamples, 0):
            r = _renderer(world.render_model, size, samples)
            for with_depth in (False, True):
                rgb = np.empty((size, size, 3), np.uint8)
                depth = np.empty((size, size), np.float32) if with_depth else None
                drawn, read = [], []
                for _ in range(args.frames):
                    r.update_scene(view.data, view.camera)
                    r._gl_context.make_current()  # Renderer's own context (mujoco is pinned in pyproject.toml)
                    start = time.perf_counter()
                    mujoco.mjr_render(r._rect, r.scene, r._mjr_context)
                    middle = time.perf_counter()
                    mujoco.mjr_readPixels(rgb, depth, r._rect, r._mjr_context)
                    drawn.append(middle - start)
                    read.append(time.perf_counter() - middle)
                row = {"size": size, "multisamples": samples, "depth": with_depth,
                       "render_ms": round(1000 * float(np.median(drawn)), 2),
                       "read_ms": round(1000 * float(np.median(read)), 2)}
                rows.append(row)
                print(f"{size}x{size}, {samples} multisamples, {'colours and depth' if with_depth else 'colours'}: "
                      f"mjr_render {row['render_ms']:.1f} ms, mjr_readPixels {row['read_ms']:.1f} ms")
            r.close()
    view.close()
    if args.json:
        cli.make_parent(args.json).write_text(json.dumps({
            "date": datetime.date.today().isoformat(), "command": "python " + " ".join(sys.argv), "gl": backend,
            "cpus": os.cpu_count(), "load_average_before": [round(v, 2) for v in load],
            "load_average_after": [round(v, 2) for v in os.getloadavg()], "frames": args.frames, "rows": rows},
            indent=1) + "\n")
    return 0


if __name__ == "__main__":
    cli.run(main)
