#!/usr/bin/env bash
# Issue 48: the running cells' checkpoints, kept where a move to a fresh machine keeps files.
#   bash research/carry_checkpoints.sh WORKTREE [--once | --restore]
# A stretch may go on on a fresh machine that has the checkouts' files but none that git ignores, and a
# study ignores its checkpoint.npz (studies/*/.gitignore): the cell in flight then started over from
# generation 0, 45 to 90 minutes lost for methods 3-5. While research/layout_study.sh runs (once, with
# --once), every 5 minutes each unfinished cell's checkpoint.npz is copied to checkpoint.carried.npz, which
# git does not ignore and research/commit_study_cells.sh never commits (it takes a cell's six named files).
# A fresh machine may also lack the worktree itself (2026-12-24: only this checkout came back), so the
# unfinished cell is mirrored, its files and carried checkpoint, into this checkout's .carried/STUDY/CELL/
# too (CARRY_TO overrides the folder): untracked, not ignored, never committed.
# --restore (research/layout_study_worktree.sh, before it starts the study) first copies a mirrored cell
# into a worktree that lacks it, then puts a carried checkpoint back where checkpoint.npz is missing, if the
# cell's log holds every generation before it; the cell then resumes from it as from a kill, the log rows
# past it dropped (the same numbers after: tests/test_runs.py).
set -euo pipefail
wt=${1:?usage: carry_checkpoints.sh WORKTREE [--once | --restore]}
PY=${PYTHON:-python3}
EVERY_S=300
mirror=${CARRY_TO:-"$(cd "$(dirname "$0")/.." && pwd)/.carried"}

name_of() { echo "$(basename "$(dirname "$1")")/$(basename "$1")"; }  # STUDY/CELL of a cell's folder
part_of() { echo "$(dirname "$1")/.$(basename "$1").part"; }  # hidden: no glob of cells matches it

carry() {
  for cell in "$wt"/studies/*/m*-s*/; do
    name=$(name_of "$cell")
    if [ -f "$cell/success.json" ]; then
      rm -f "$cell/checkpoint.carried.npz"  # finished: nothing to carry
      rm -rf "${mirror:?}/$name"
    elif [ -f "$cell/checkpoint.npz" ]; then
      # the study replaces checkpoint.npz by a rename, so this reads a whole one; so does a reader of the copy
      { cp "$cell/checkpoint.npz" "$cell/.checkpoint.carried.part" &&
        mv "$cell/.checkpoint.carried.part" "$cell/checkpoint.carried.npz" &&
        mirror_cell "$cell" "$mirror/$name"; } ||
        echo "carry_checkpoints.sh: ${cell}checkpoint.npz not copied this time" >&2  # the loop goes on
    fi
  done
  rmdir "$mirror"/* "$mirror" 2> /dev/null || true  # no empty folders left behind
}

# the carried checkpoint first, the files the study appends to after it: the mirror's log then holds
# every generation before its checkpoint (rows past it are dropped at the resume)
mirror_cell() {
  local cell=$1 to=$2 part
  part=$(part_of "$to")
  rm -rf "$part" && mkdir -p "$part"
  cp "$cell/checkpoint.carried.npz" "$part/"
  for f in "$cell"/*; do
    case $(basename "$f") in checkpoint.npz | checkpoint.carried.npz) ;; *) cp -p "$f" "$part/" ;; esac
  done
  rm -rf "$to" && mv "$part" "$to"
}

restore() {
  for kept in "$mirror"/*/m*-s*/; do
    [ -d "$kept" ] || continue
    name=$(name_of "$kept")
    cell=$wt/studies/$name
    [ ! -e "$cell" ] || continue  # the worktree's own copy is at least as new
    part=$(part_of "$cell")
    mkdir -p "$(dirname "$cell")" && rm -rf "$part"
    cp -a "$kept" "$part" && mv "$part" "$cell"
    echo "copied studies/$name from $(basename "$mirror")/ (the worktree was lost with the last machine)"
  done
  for carried in "$wt"/studies/*/m*-s*/checkpoint.carried.npz; do
    [ -f "$carried" ] || continue
    cell=$(dirname "$carried")
    [ ! -f "$cell/checkpoint.npz" ] && [ ! -f "$cell/success.json" ] || continue
    generation=$("$PY" -c "import numpy, sys; print(int(numpy.load(sys.argv[1])['generation']))" "$carried")
    rows=$(($(wc -l < "$cell/log.csv") - 1))
    if [ "$rows" -ge "$generation" ]; then
      cp "$carried" "$cell/checkpoint.npz"
      echo "put back ${cell#"$wt"/}/checkpoint.npz: generation $generation (carried from the last machine)"
    else
      echo "${cell#"$wt"/}: the carried checkpoint is at generation $generation, its log holds $rows: the cell starts over"
    fi
  done
}
case "${2:-}" in
  --once) carry; exit 0 ;;
  --restore) restore; exit 0 ;;
  "") ;;
  *) echo "error: carry_checkpoints.sh: $2: expected --once or --restore" >&2; exit 2 ;;
esac
for _ in $(seq 60); do  # the study may still be starting
  pgrep -f "bash research/layout_study.sh" > /dev/null && break
  sleep 1
done
while pgrep -f "bash research/layout_study.sh" > /dev/null; do
  carry
  sleep "$EVERY_S"
done
carry
