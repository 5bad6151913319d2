"""Milliseconds per video frame, drawn three ways: "geoms" (the trail as boxes in the MuJoCo scene,
the first way), "whole" (the trail painted over the picture, khepmj.viz.trail, the whole scene
rendered each frame) and "patch" (the default: the trail painted over a still of the arena rendered
once, with the robot's square rendered into it, khepmj.viz.patch).

  python scripts/bench_render.py [--frames 50] [--sizes 480x480 320x240] \
      [--json docs/data/performance/bench-render.json]

Per size, the median over --frames frames with a TRAIL_POINTS-point trail (a 2000-step path, the
most expensive), each frame drawn all three ways one after the other (in turn first or last) so
that a busy machine slows them alike; the bare frame (pose and a whole render, no trail); the
overlay's own painting; and the whole write_video pipeline per frame, geoms and the default: a
2000-step run filmed in --frames frames (its trail growing to TRAIL_POINTS points), the
simulation, the view's set-up (the still included) and H.264 included.
"""

import datetime
import json
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from khepmj.cli import common as cli
from khepmj.viz import gl, render, trail
from khepmj.world.world import World


def _ms(fn, *args) -> float:
    start = time.perf_counter()
    fn(*args)
    return 1000 * (time.perf_counter() - start)


def main() -> int:
    p = cli.Parser(description=__doc__)
    p.add_argument("--frames", type=int, default=50)
    p.add_argument("--sizes", nargs="+", default=["480x480", "320x240"])
    cli.json_output(p)
    args = p.parse_args()
    cli.refuse_existing([("--json", args.json)], args.force)  # before minutes of timing, not after
    backend = gl.choose()
    world = World("paper")
    t = np.linspace(0.0, 1.0, 2001)
    path = np.column_stack([100 + 800 * t, 500 + 300 * np.sin(6 * t), np.full_like(t, 0.3)])
    genome = np.zeros(323)
    genome[289:] = 1.0  # drives forward
    load = os.getloadavg()
    print(f"MUJOCO_GL={backend}, {os.cpu_count()} CPUs, load average {load[0]:.1f}, median of {args.frames} frames")
    sizes = {}
    for text in args.sizes:
        width, height = (int(v) for v in text.split("x"))
        views = {"geoms": render.TopDownView(world, (width, height), "geoms"),
                 "whole": render.TopDownView(world, (width, height), patch=False),
                 "patch": render.TopDownView(world, (width, height))}
        ms = {"bare": [], **{kind: [] for kind in views}, "overlay_painting": []}
        for i, step in enumerate(np.linspace(1000, 2000, args.frames).astype(int)):
            for kind in list(views)[::1 if i % 2 else -1]:
                ms[kind].append(_ms(views[kind].frame, path, int(step)))
            view = views["whole"]
            view.pose(*path[step])
            view.renderer.update_scene(view.data, view.camera)
            ms["bare"].append(_ms(view.renderer.render))
            rgb, depth = trail.render_with_depth(view.renderer)
            ms["overlay_painting"].append(_ms(view.overlay.draw, rgb, depth, path[:step + 1]))
        for view in views.values():
            view.close()
        figures = {f"{k}_ms": round(float(np.median(v)), 2) for k, v in ms.items()}
        with tempfile.TemporaryDirectory() as tmp:
            for kind in trail.TRAILS:
                start = time.perf_counter()
                n = render.write_video(genome, world, Path(tmp) / "b.mp4", starts=np.array([[150.0, 480.0, 0.3]]),
                                       max_steps=2000, size=(width, height), every=2000 // args.frames, hold_s=0,
                                       trail=kind)
                figures[f"write_video_{kind}_ms"] = round(1000 * (time.perf_counter() - start) / n, 2)
        figures["whole_over_patch"] = round(figures["whole_ms"] / figures["patch_ms"], 2)
        figures["geoms_over_patch"] = round(figures["geoms_ms"] / figures["patch_ms"], 2)
        sizes[text] = figures
        print(f"{text}: {figures['bare_ms']:.1f} ms bare frame; with a {trail.TRAIL_POINTS}-point trail "
              f"{figures['geoms_ms']:.1f} ms as geoms, {figures['whole_ms']:.1f} ms painted over the whole "
              f"scene, {figures['patch_ms']:.1f} ms painted over the still and the robot's square "
              f"({figures['whole_over_patch']:.2f}x faster than whole; painting "
              f"{figures['overlay_painting_ms']:.1f} ms); write_video {figures['write_video_geoms_ms']:.1f} -> "
              f"{figures['write_video_overlay_ms']:.1f} ms per frame ({n} frames of a 2000-step run, "
              "simulation and H.264 included)")
    if args.json:
        cli.make_parent(args.json).write_text(json.dumps({
            "date": datetime.date.today().isoformat(), "command": "python " + " ".join(sys.argv),
            "gl": backend, "cpus": os.cpu_count(), "load_average_before": [round(v, 2) for v in load],
            "load_average_after": [round(v, 2) for v in os.getloadavg()], "frames": args.frames,
            "trail_points": trail.TRAIL_POINTS, "sizes": sizes}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    cli.run(main)
