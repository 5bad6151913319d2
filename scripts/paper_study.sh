#!/usr/bin/env bash
# The paper's experiment (docs/REPRODUCTION.md) and the studies beside it, in the order that keeps
# every table balanced: each line is a resumable study command (a finished cell is skipped, a
# stopped one continues from its checkpoint), so this whole script may be killed at any moment
# and started again, on this machine or a fresh clone.
#   nohup bash scripts/paper_study.sh > studies/paper_study.log 2>&1 &
# The planar robot model (docs/MODEL.md) because the plan costs about 33 hours of 2 cores on it
# and over twice that on the wheeled one (docs/PERFORMANCE.md); the wheeled spot check beside it.
set -euo pipefail
cd "$(dirname "$0")/.."
study() { python scripts/study.py --no-progress "$@"; }

# 0. methods 1 and 2 first: the calibration of arena/paper.xml (docs/REPRODUCTION.md) checked on this robot
study --methods 1,2 --seeds 0-9 --arena paper --set world.model=planar --out studies/paper
# 1. the methods of 100 and 660-960 evaluations a generation, the paper's 10 runs (about 4 h)
study --methods 1,2,6,7,8,9 --seeds 0-9 --arena paper --set world.model=planar --out studies/paper
# 2. the methods of 6,000 evaluations a generation, 5 runs (about 12 h): a table of all ten
study --methods 3,4,5,10 --seeds 0-4 --out studies/paper
# 3. the wheeled spot check: methods 2 and 8, 5 seeds, the default robot (about 1 h); the folder also holds
#    the cells made on the wheeled robot before 2026-12-14 (methods 1 and 2, 10 runs; 6 and 7, seed 0)
study --methods 2,8 --seeds 0-4 --arena paper --out studies/paper-wheeled
# 4. the same cheap methods on arena/open.xml: how the verdicts move with the layout (about 4 h)
study --methods 1,2,6,7,8,9 --seeds 0-9 --arena open --set world.model=planar --out studies/open
# 5. the dear methods to 10 runs (about 12 h)
study --methods 3,4,5,10 --seeds 0-9 --out studies/paper
