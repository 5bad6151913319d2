#!/usr/bin/env bash
# Issue 48: (re)start research/layout_study.sh in its pinned worktree, on this machine or a fresh one.
#   bash research/layout_study_worktree.sh [WORKTREE]     (default ../study-wt)
# Makes the worktree at the study's commit (PINNED) with its own venv if it is missing, copies into
# it every finished cell of methods 1-8 of studies/open and studies/ks-lamp that this checkout has
# committed and it lacks (so they are skipped, not run again), and starts the study in the
# background unless it runs already. A fresh machine lost the running cell's checkpoint: that cell
# starts over, unless research/carry_checkpoints.sh (started here beside the study) carried its checkpoint
# (into the worktree, and mirrored into this checkout's .carried/ for a machine that lost the worktree).
# Only cells are copied: this checkout's studies/open/study.yaml lists methods 11 and
# 12, which the pinned commit does not know, so the worktree keeps its own (the study grows it by
# methods 3-5 itself); studies/ks-lamp, made after the pinned commit, takes this checkout's.
# Then, from this checkout: bash research/commit_study_cells.sh --from WORKTREE "message".
set -euo pipefail
cd "$(dirname "$0")/.."
PINNED=2b13871  # the commit every cell of issue 48 runs at (docs/REPRODUCTION.md)
wt=${1:-../study-wt}

if [ ! -d "$wt" ]; then
  git worktree prune
  git worktree add --detach "$wt" "$PINNED"
fi
[ "$(git -C "$wt" rev-parse --short=7 HEAD)" = "$PINNED" ] || { echo "error: $wt is not at $PINNED" >&2; exit 2; }
[ -x "$wt/.venv/bin/python" ] || { python3 -m venv "$wt/.venv" && "$wt/.venv/bin/pip" install -q -e "$wt"; }

for study in open ks-lamp; do
  mkdir -p "$wt/studies/$study"
  [ -f "$wt/studies/$study/study.yaml" ] || cp "studies/$study/study.yaml" "$wt/studies/$study/"
  for cell in studies/$study/m[1-8]-s*/; do
    name=$(basename "$cell")
    [ -f "$cell/success.json" ] && [ ! -f "$wt/studies/$study/$name/success.json" ] || continue
    rm -rf "${wt:?}/studies/$study/$name"  # a stopped copy of a cell this checkout has finished
    cp -a "$cell" "$wt/studies/$study/$name"
    echo "copied studies/$study/$name"
  done
done

# a cell in flight on the last machine: its mirror copied back and its carried checkpoint put back where
# this machine lacks them
PYTHON="$wt/.venv/bin/python" bash research/carry_checkpoints.sh "$wt" --restore

if pgrep -f "bash research/layout_study.sh" > /dev/null; then
  echo "layout_study.sh runs already"
else
  # only the study goes to the background, its output to the log: a backgrounded `cd && ...` list
  # would keep a subshell holding this script's stdout, so a caller piping it waited for the study
  (cd "$wt" && { PYTHON=.venv/bin/python setsid nohup bash research/layout_study.sh < /dev/null >> layout_study.log 2>&1 & })
  echo "started: tail -f $wt/layout_study.log"
fi
if ! pgrep -f "bash research/carry_checkpoints.sh" > /dev/null; then
  { setsid nohup bash research/carry_checkpoints.sh "$wt" < /dev/null >> "$wt/layout_study.log" 2>&1 & }
  echo "carrying the running cells' checkpoints every 5 minutes (research/carry_checkpoints.sh)"
fi
