#!/usr/bin/env bash
# Commit the finished cells of the project's recorded studies (docs/STUDY.md) while they run: a cell's
# six small files once its success.json exists, and each study's reports. Never checkpoint.npz, never
# a running cell (committing one, then checking it out again, once left a log with holes).
#   bash scripts/commit_study_cells.sh ["commit message"]
set -euo pipefail
cd "$(dirname "$0")/.."
for s in studies/paper studies/paper-planar studies/open; do
  [ -d "$s" ] || continue
  for c in "$s"/m*-s*/; do
    [ -f "$c/success.json" ] || continue
    git add "$c"/{best.npz,cell.json,config.yaml,log.csv,patterns.csv,success.json}
  done
  # the reports from this checkout's code (a study started on older code writes its own older form)
  python scripts/study.py --report "$s" > /dev/null
  for f in study.yaml report.md summary.csv methods.csv claims.csv fitness.png success.png patterns.png; do
    if [ -f "$s/$f" ]; then git add "$s/$f"; fi
  done
done
n=$(git diff --cached --name-only | grep -c "success.json" || true)
if ! git diff --cached --quiet; then
  git commit -qm "${1:-studies: finished cells ($n new)}"
  git log --oneline -1
fi
