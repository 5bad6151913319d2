"""research/bench_lanes.py: a lane times the test of a committed cell's best controller."""

import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "research"))

import bench_lanes  # noqa: E402


def test_a_lane_times_the_test_once_its_start_has_come():
    start = time.time() + 0.3
    seconds = bench_lanes.lane(str(ROOT / "studies" / "paper" / "m3-s0"), 1, 1, start)
    assert time.time() - start >= seconds > 0
