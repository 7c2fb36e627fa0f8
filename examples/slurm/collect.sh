#!/usr/bin/env bash
# The run table and the seed statistics of a finished sweep (examples/slurm/sweep.sbatch or
# examples/sweep.sh): examples/slurm/collect.sh [OUT_DIR] [CLI]
set -euo pipefail
OUT=${1:-build/sweep}
CLI=${2:-build/cli/tpg-explain}
{
  echo "# tpg-explain-runs 1"
  echo "setting,params,seed,accuracy_0_99,distance_0_99,accuracy_1000_1499"
  cat "$OUT"/rows/*.csv
} > "$OUT/runs.csv"
"$CLI" seed-stats "$OUT/runs.csv" | tee "$OUT/seed_stats.md"
