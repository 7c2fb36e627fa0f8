#!/usr/bin/env bash
# The study's PPO column (spec/protocol.md, docs/ppo.md): PPO with SB3's defaults and the study's
# budget (100 M environment steps, 16 environments, 2 x 64 ReLU) on static50, static100 and
# dynamic, then every PPO cell of the study's tables I, II and IV (plus dynamic -> static50 and
# static100) on the study's forests 0..99 and on the held-out forests 1000..1499.
#
#   examples/reproduce_ppo.sh [CLI] [OUT_DIR]
#
# CLI defaults to build/cli/tpg-explain, OUT_DIR to build/ppo. SEEDS (default "1"), STEPS
# (default 100000000), THREADS (default 2; PPO uses at most 2, results are the same at 1 or 2),
# SETUPS (default "static50 static100 dynamic"). Each run keeps a checkpoint and a learning curve
# in OUT_DIR/SETUP-SEED/ and resumes from it when run again (about 40 minutes a run on 2 free
# cores); EVAL_ONLY=1 skips training. Writes OUT_DIR/results_ppo.md.
set -euo pipefail
cd "$(dirname "$0")/.."
CLI=${1:-build/cli/tpg-explain}
OUT=${2:-build/ppo}
SEEDS=${SEEDS:-1}
STEPS=${STEPS:-100000000}
THREADS=${THREADS:-2}
SETUPS=${SETUPS:-static50 static100 dynamic}
CONFIG=examples/ppo/study.json
mkdir -p "$OUT"

if [ "${EVAL_ONLY:-0}" != 1 ]; then
  for setup in $SETUPS; do
    for seed in $SEEDS; do
      d="$OUT/$setup-$seed"
      mkdir -p "$d"
      echo "== PPO on $setup, seed $seed, $STEPS steps ($d)" >&2
      "$CLI" train --algo ppo --env "examples/envs/$setup.json" --config "$CONFIG" \
        --steps "$STEPS" --seed "$seed" --threads "$THREADS" -o "$d/model.json" \
        --checkpoint "$d" --resume --curve "$d/curve.csv" --json >> "$d/updates.jsonl" \
        2>> "$d/progress.log"
    done
  done
fi

cell() {  # model env seeds -> "P%, D m"
  "$CLI" eval "$1" --env "examples/envs/$2.json" --seeds "$3" --json |
    python3 -c 'import json,sys; s=json.load(sys.stdin); print("%.1f%%, %.2f m" % (100*s["accuracy"], s["mean_final_y"]))'
}

{
  echo "| table | trained on | evaluated on | seed | 0..99 | 1000..1499 |"
  echo "|---|---|---|---|---|---|"
  for seed in $SEEDS; do
    for pair in "I static50 static50" "I static100 static100" "II static50 static100" \
                "II static100 static50" "IV dynamic dynamic" "- dynamic static50" \
                "- dynamic static100"; do
      set -- $pair
      m="$OUT/$2-$seed/model.json"
      [ -f "$m" ] || continue
      echo "| $1 | $2 | $3 | $seed | $(cell "$m" "$3" 0..99) | $(cell "$m" "$3" 1000..1499) |"
    done
  done
} | tee "$OUT/results_ppo.md"
