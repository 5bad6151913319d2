"""`khepmj bench` runs end to end at a tiny size and writes its figures (what they are is the benchmark's
business, docs/PERFORMANCE.md; here only that every rate is a positive number and the JSON says what ran)."""

import json
import subprocess
import sys
from pathlib import Path

from cli import one_line_error

ROOT = Path(__file__).resolve().parent.parent


def test_the_evaluator_bench_writes_its_figures(tmp_path):
    out = tmp_path / "bench.json"
    r = subprocess.run([sys.executable, "-m", "khepmj", "bench", "--batch", "8", "--steps", "10", "--repeats", "1",
                        "--models", "planar", "--no-before", "--threads", "1", "--json", str(out)],
                       capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    res = json.loads(out.read_text())
    assert res["model"] == "planar" and res["batch"] == 8 and res["steps_per_job"] == 10 and res["threads"] == 1
    for key in ("closed_loop_control_steps_per_s", "open_loop_control_steps_per_s", "numpy_loop_control_steps_per_s"):
        assert res[key] > 0, key
    assert "closed_loop_control_steps_per_s" in r.stdout


def test_an_existing_json_is_kept_unless_forced(tmp_path):
    out = tmp_path / "bench.json"
    out.write_text("{}\n")
    args = [sys.executable, "-m", "khepmj", "bench", "--batch", "4", "--steps", "5", "--repeats", "1", "--models",
            "planar", "--no-before", "--threads", "1", "--json", str(out)]
    r = subprocess.run(args, capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert f"--json {out}: exists; pass --force" in one_line_error(r) and r.stdout == ""
    assert out.read_text() == "{}\n"
    r = subprocess.run(args + ["--force"], capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert r.returncode == 0 and json.loads(out.read_text())["batch"] == 4, r.stderr[-1000:]


def test_the_checkout_benchmarks_keep_an_existing_json(tmp_path):
    # the render and Ray benchmarks run minutes before they write: the refusal comes first, in one line
    out = tmp_path / "figures.json"
    out.write_text("{}\n")
    for script in ("scripts/bench_render.py", "scripts/bench_ray.py"):
        r = subprocess.run([sys.executable, script, "--json", str(out)], capture_output=True, text=True, cwd=ROOT,
                           timeout=300)
        assert f"--json {out}: exists; pass --force" in one_line_error(r) and r.stdout == "", script
        assert out.read_text() == "{}\n", script
        r = subprocess.run([sys.executable, script, "--frames", "x"], capture_output=True, text=True, cwd=ROOT,
                           timeout=300)
        assert "--frames" in one_line_error(r), script  # a bad value (render) or an unknown option (Ray)
