#!/usr/bin/env bash
# The RL comparison of docs/REPRODUCTION.md (issue 19): PPO at 20M environment steps, 3 seeds, both
# policies, its learning curve tested every 1M steps (so 5M and 20M are exact curve points), beside
# methods 2 and 8 at the same environment steps (counted by replaying their runs: research/env_steps.py).
# Resumable: run it again and every finished part is skipped, a stopped PPO run goes on from its last
# curve point. Cost, measured 2026-12-14 on 2 shared cores: PPO trains at ~8k environment steps/s on
# one core and each test takes ~25-30 s, so one run is ~50 min and the six ~5 hours (one core); the
# replays, 4-8 min each (method 8 up to 20M steps) on one shared core.
# studies/paper-planar/m*-s* are the planar cells (research/paper_study.sh): the replay refuses a log it does
# not reproduce. The method 2 and 8 counts of 2026-12-14 are already in studies/rl/m*-s*/ (skipped; the
# method 8 ones, made before their planar cells existed, are made again, checked, once those exist).
# Needs the [rl] extra (README). Results under studies/rl/ (small JSON files; model.zip is ~100 kB), read
# into studies/rl/report.md by scripts/rl_report.py.
# POLICIES (default "mlp17 64x64") picks the PPO runs and REPLAYS=0 skips the replays, so that two shards
# can share two cores: POLICIES=mlp17 bash research/rl_study.sh & POLICIES=64x64 REPLAYS=0 bash research/rl_study.sh
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHON=${PYTHON:-python3}
OUT=${OUT:-studies/rl}
STEPS=${STEPS:-20M}
POLICIES=${POLICIES:-mlp17 64x64}
REPLAYS=${REPLAYS:-1}
mkdir -p "$OUT"
for seed in 0 1 2; do
  for policy in $POLICIES; do
    run="$OUT/ppo-$policy-s$seed"
    [ -f "$run/result.json" ] && continue
    "$PYTHON" scripts/rl_baseline.py --out "$run" --steps "$STEPS" --curve-points 20 --policy "$policy" \
      --seed "$seed" --arena paper --model planar
  done
done
[ "$REPLAYS" = 1 ] || { "$PYTHON" scripts/rl_report.py "$OUT"; exit 0; }
# methods 2 and 8 as the paper study runs them (planar robot, its configs), replayed and counted; where the
# study has the cell, its log.csv checks the replay generation by generation (a count made before the
# cell existed is made again, checked, once it does)
for method in 2 8; do
  for seed in 0 1 2; do
    cell="$OUT/m$method-s$seed"
    src="studies/paper-planar/m$method-s$seed"
    if [ -f "$cell/steps.json" ]; then
      grep -q '"generations_checked_against_log": 0,' "$cell/steps.json" && [ -f "$src/success.json" ] || continue
    fi
    mkdir -p "$cell"
    if [ ! -f "$src/success.json" ]; then
      src="$cell"
      PYTHONPATH=".${PYTHONPATH:+:$PYTHONPATH}" "$PYTHON" - "$method" "$seed" "$cell/config.yaml" <<'PY'
import sys, yaml
from khepmj import config
cfg, _ = config.load(method=int(sys.argv[1]), overrides=["world.model=planar", f"seed={sys.argv[2]}"])
open(sys.argv[3], "w").write(yaml.safe_dump(cfg.to_dict(), sort_keys=False))
PY
    fi
    "$PYTHON" research/env_steps.py "$src" --marks 5M 20M --threads 1 --json "$cell/steps.json.tmp"
    mv "$cell/steps.json.tmp" "$cell/steps.json"
  done
done
# report.md, summary.csv and curve.png from the JSON above (khepmj.rl.report)
"$PYTHON" scripts/rl_report.py "$OUT"
echo "done: $OUT"
