#!/usr/bin/env bash
# Issue 48: the co-evolutions on the layouts nobody chose. studies/open grows methods 3, 4 and 5;
# studies/ks-lamp runs methods 1-8 on Khepera Simulator 2.0's own lamp world (arena/ks-lamp.xml,
# fixed before any of its runs). Each line is a resumable study command (a finished cell is skipped,
# a stopped one continues from its checkpoint, the study's fingerprint is checked at each resume), so
# the script may be killed at any moment and started again. Run it from a worktree pinned at one
# commit, with its own venv, so that work on main cannot disturb a running cell (docs/STUDY.md);
# research/layout_study_worktree.sh does all of this, on a fresh machine too. By hand:
#   git worktree add --detach ../study-wt HEAD && cd ../study-wt && python3 -m venv .venv
#   .venv/bin/pip install -e . && PYTHON=.venv/bin/python nohup bash research/layout_study.sh > layout_study.log 2>&1 &
# then, from main, bring the finished cells over and commit them:
#   bash research/commit_study_cells.sh --from ../study-wt
# Order: whole methods cheapest first, so that the claims fill in as early as the compute allows
# (issue 48's cut: methods 1, 2, 3, 5, 6, 8 of ks-lamp first, then 4 and 7). Cell times on 2 cores,
# from studies/paper: methods 1-2 about 1 min, 6-8 about 7 min, 3-5 about 50 min.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PYTHON:-python}
study() { "$PY" scripts/study.py --no-progress "$@"; }

# Method 1 starts "at the center of the environment"; in lamp.world the centre is the lamp itself, on
# its cork. Fixed before any ks-lamp run: method 1 starts where the paper layout's centre stands from
# its lamp (arena/paper.xml: lamp at 830, 780, so 330 mm west and 280 mm south of it), facing +x:
# (170, 220, 0). The key is read by method 1 only (coevolution.fixed_start).
KS_LAMP=(--arena ks-lamp --set "coevolution.fixed_start=[170,220,0]")
study --methods 1,2,6,8 --seeds 0-9 "${KS_LAMP[@]}" --out studies/ks-lamp   # about 2.5 h
study --methods 3,4,5 --seeds 0-9 --out studies/open                         # about 25 h
study --methods 3,5 --seeds 0-9 --out studies/ks-lamp                        # about 17 h
study --methods 7,4 --seeds 0-9 --out studies/ks-lamp                        # about 9.5 h
