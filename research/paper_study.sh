#!/usr/bin/env bash
# The paper's experiment (docs/REPRODUCTION.md) and the studies beside it, in the order that keeps
# every table balanced: each line is a resumable study command (a finished cell is skipped, a
# stopped one continues from its checkpoint), so this whole script may be killed at any moment
# and started again, on this machine or a fresh clone.
#   nohup bash research/paper_study.sh > studies/paper_study.log 2>&1 &
# The wheeled robot (the default), because the planar one, cheaper by 2.2x, did not evolve the same:
# 10 runs of method 2 gave 66.9 % on wheels and 47.3 % on the planar base, intervals apart
# (docs/REPRODUCTION.md). Its cells took 52.7 h of wall time on 2 cores (the sum of wall_seconds in
# summary.csv: 42.1 h studies/paper, 9.7 h studies/open, 0.9 h studies/paper-planar), and step 3's RL
# about 5 h of one core (docs/PERFORMANCE.md); what the issues require comes first (steps 1-7), the
# optional last (step 8).
set -euo pipefail
cd "$(dirname "$0")/.."
# each study writes a line to the log per cell started, resumed or done, with the time left
study() { python scripts/study.py "$@"; }

# 1. the methods of 100 and 660-960 evaluations a generation, the paper's 10 runs (about 6 h)
study --methods 1,2,6,7,8,9 --seeds 0-9 --arena paper --out studies/paper
# 2. the planar check beside it: method 8, 5 seeds, on the planar robot (methods 1 and 2 have 10 runs)
study --methods 8 --seeds 0-4 --arena paper --set world.model=planar --out studies/paper-planar
# 3. reinforcement learning beside methods 2 and 8 at equal environment steps (issue 19; about 5 h of one
#    core, docs/REPRODUCTION.md), on the planar robot as the cells of step 2; one policy a core
POLICIES=mlp17 bash research/rl_study.sh > studies/rl/mlp17.log 2>&1 &
POLICIES=64x64 REPLAYS=0 bash research/rl_study.sh > studies/rl/64x64.log 2>&1 || true
wait $! || echo "step 3 stopped (it needs the [rl] extra, README); the studies go on"
# 4. the paper's methods of 6,000 evaluations a generation, 5 runs (about 20 h): the paper's table whole.
#    Method 10 (beyond the paper) waits for step 6, so that issue 12's experiment is finished first.
study --methods 3,4,5 --seeds 0-4 --out studies/paper
# 5. the cheap methods on arena/open.xml: how the verdicts move with the layout (about 5 h)
study --methods 1,2,6,7,8,9 --seeds 0-9 --arena open --out studies/open
# 6. method 10 to the 10 runs issue 13 asks for (about 8 h)
study --methods 10 --seeds 0-9 --out studies/paper
# 7. method 10 on arena/open.xml beside the others there (issue 13; about 12 h)
study --methods 10 --seeds 0-9 --arena open --out studies/open
# 8. methods 3, 4 and 5 to 10 runs, which issue 12 asks for "if the compute allows" (about 20 h): last,
#    after everything the issues require
study --methods 3,4,5,10 --seeds 0-9 --out studies/paper
