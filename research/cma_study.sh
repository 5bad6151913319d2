#!/usr/bin/env bash
# Issue 49: methods 11 and 12 (methods 8 and 2 with CMA-ES robots), seeds 0-9, in studies/paper and
# studies/open, beside the layout study on the second core (--threads 1). Resumable like every study
# command; run it from a worktree pinned at one commit with its own venv (research/layout_study.sh says
# how), then bring the cells over with `bash research/commit_study_cells.sh --from WORKTREE`.
# Cheapest first: method 12 (100 evaluations a generation) on both layouts, then method 11 (660).
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PYTHON:-python}
study() { "$PY" scripts/study.py --no-progress --threads 1 "$@"; }

study --methods 12 --seeds 0-9 --out studies/paper
study --methods 12 --seeds 0-9 --out studies/open
study --methods 11 --seeds 0-9 --out studies/paper
study --methods 11 --seeds 0-9 --out studies/open
