#!/usr/bin/env bash
# Commit the finished cells of the project's recorded studies (docs/STUDY.md) while they run: a cell's
# six small files once its success.json exists, each study's reports, the RL comparison's finished
# runs and docs/REPRODUCTION.md's lead tables. Never checkpoint.npz, never a running cell (committing
# one, then checking it out again, once left a log with holes).
#   bash research/commit_study_cells.sh [--from WORKTREE] ["commit message"]
# --from: first copy the finished cells (and study.yaml) of a study running in another worktree
# (research/layout_study.sh runs from one pinned at a commit) into this checkout.
set -euo pipefail
cd "$(dirname "$0")/.."
# this checkout's khepmj writes the reports, whichever copy is installed (a worktree's, for instance)
export PYTHONPATH="$PWD${PYTHONPATH:+:$PYTHONPATH}"
if [ "${1:-}" = "--from" ]; then
  from=$2
  shift 2
  for src in "$from"/studies/*/; do
    s=studies/$(basename "$src")
    [ -f "$src/study.yaml" ] || continue
    mkdir -p "$s"
    [ ! -f "$src/.gitignore" ] || cp "$src/.gitignore" "$s/.gitignore"
    # study.yaml: the union of both sides' methods and seeds (two worktrees may grow one study, each
    # by its own methods); every other key must agree
    python - "$src/study.yaml" "$s/study.yaml" <<'PY'
import sys
from pathlib import Path
from khepmj.study.folder import load_definition, write_definition
src, dst = Path(sys.argv[1]).parent, Path(sys.argv[2]).parent
theirs = load_definition(src)
if (dst / "study.yaml").is_file():
    ours = load_definition(dst)
    a, b = ours.to_dict(), theirs.to_dict()
    differ = [k for k in a if k not in ("methods", "seeds") and a[k] != b.get(k)]
    if differ:
        sys.exit(f"{dst}: study.yaml differs from {src}'s at {differ[0]}: not merged")
    theirs.methods = sorted(set(ours.methods) | set(theirs.methods))
    theirs.seeds = sorted(set(ours.seeds) | set(theirs.seeds))
write_definition(dst, theirs)
PY
    for cell in "$src"/m*-s*/; do
      [ -f "$cell/success.json" ] || continue
      mkdir -p "$s/$(basename "$cell")"
      cp "$cell"/{best.npz,cell.json,config.yaml,log.csv,patterns.csv,success.json} "$s/$(basename "$cell")/"
    done
  done
fi
for s in studies/paper studies/paper-planar studies/paper-upright studies/open studies/open-planar studies/ks-lamp; do
  [ -d "$s" ] || continue
  # the reports first, from this checkout's code (a study started on older code writes its own older
  # form); then exactly the cells they count, so that a cell finishing meanwhile waits for the next commit
  if ! python scripts/study.py --report "$s" > /dev/null; then
    echo "$s: its report failed (above); nothing of it committed" >&2
    continue
  fi
  python - "$s" <<'PY' | while read -r cell; do git add "$s/$cell"/{best.npz,cell.json,config.yaml,log.csv,patterns.csv,success.json}; done
import csv, sys
for row in csv.DictReader(open(f"{sys.argv[1]}/summary.csv")):
    print(f"m{row['method']}-s{row['seed']}")
PY
  # .gitignore: the rule the study wrote to keep its checkpoints out of git, committed with its first cells
  for f in .gitignore study.yaml report.md summary.csv methods.csv claims.csv fitness.png success.png patterns.png points.png; do
    if [ -f "$s/$f" ]; then git add "$s/$f"; fi
  done
done
# the RL comparison (research/rl_study.sh): a PPO run once its result.json exists, a replay's count
for r in studies/rl/ppo-*/ studies/rl/m*-s*/; do
  [ -d "$r" ] || continue
  if [ -f "$r/result.json" ]; then git add "$r"/{config.json,curve.json,result.json,model.zip}; fi
  if [ -f "$r/steps.json" ]; then git add "$r/steps.json"; [ ! -f "$r/config.yaml" ] || git add "$r/config.yaml"; fi
done
# and its report, from the runs just added (scripts/rl_report.py)
if [ -d studies/rl ] && python scripts/rl_report.py studies/rl > /dev/null; then
  git add studies/rl/{report.md,summary.csv,curve.png}
fi
# and the tables docs/REPRODUCTION.md leads with, from the methods.csv and claims.csv just written (the
# whole page is added: keep other edits to it out of the working tree while this runs; research/lead_tables.py)
if python research/lead_tables.py > /dev/null; then
  git add docs/REPRODUCTION.md
fi
n=$(git diff --cached --name-only | grep -c "success.json" || true)
if ! git diff --cached --quiet; then
  git commit -qm "${1:-studies: finished cells ($n new)}"
  git log --oneline -1
fi
