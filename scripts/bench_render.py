"""Seconds per video frame: posing, drawing the trail, rendering, captioning, encoding.

  python scripts/bench_render.py [--frames 50] [--sizes 480x480 320x240]

Prints the median over --frames frames per size, for a frame with a 2000-step trail
(the most expensive) and for the whole write_video pipeline (H.264 included).
"""

import argparse
import os
import tempfile
import time
from pathlib import Path

import numpy as np

from khepmj.cli import common as cli
from khepmj.viz import gl, render
from khepmj.world.world import World


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--frames", type=int, default=50)
    p.add_argument("--sizes", nargs="+", default=["480x480", "320x240"])
    args = p.parse_args()
    backend = gl.choose()
    world = World("paper")
    # a long synthetic path: the trail holds its full TRAIL_POINTS segments
    t = np.linspace(0.0, 1.0, 2001)
    path = np.column_stack([100 + 800 * t, 500 + 300 * np.sin(6 * t), np.full_like(t, 0.3)])
    print(f"MUJOCO_GL={backend}, {os.cpu_count()} CPUs, median of {args.frames} frames")
    for text in args.sizes:
        width, height = (int(v) for v in text.split("x"))
        view = render.TopDownView(world, (width, height))
        steps = np.linspace(1000, 2000, args.frames).astype(int)
        times = []
        for step in steps:
            start = time.perf_counter()
            view.frame(path, int(step))
            times.append(time.perf_counter() - start)
        bare = []
        for _ in range(args.frames):
            start = time.perf_counter()
            view.pose(*path[0])
            view.renderer.update_scene(view.data, view.camera)
            view.renderer.render()
            bare.append(time.perf_counter() - start)
        view.close()
        with tempfile.TemporaryDirectory() as tmp:
            genome = np.zeros(323)
            genome[289:] = 1.0  # drives forward
            start = time.perf_counter()
            n = render.write_video(genome, world, Path(tmp) / "b.mp4", starts=np.array([[150.0, 480.0, 0.3]]),
                                   max_steps=args.frames - 1, size=(width, height), every=1, hold_s=0)
            whole = (time.perf_counter() - start) / n
        print(f"{text}: {1000 * np.median(bare):.1f} ms bare frame, {1000 * np.median(times):.1f} ms "
              f"with a {render.TRAIL_POINTS}-point trail, {1000 * whole:.1f} ms per frame in write_video "
              f"({n} frames, short trail, simulation and H.264 included)")
    return 0


if __name__ == "__main__":
    cli.run(main)
