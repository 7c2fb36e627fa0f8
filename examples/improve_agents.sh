#!/usr/bin/env bash
# The improved protocol (docs/results.md, "improved" rows): for each setting, train several run
# seeds for more generations than the study (the study's params otherwise), pick the run with the
# best accuracy on VALIDATION forests 1000..1099 (never the evaluation seeds), then evaluate the
# pick on the study's forests 0..99. Seed 1 continues the study-protocol run from its checkpoint.
#
#   examples/improve_agents.sh [CLI] [STUDY_DIR] [OUT_DIR]
#
# SEEDS (default "1 2 3"), GENERATIONS (default 400), THREADS (default: all cores),
# SETUPS (default "static50 static100 dynamic").
set -euo pipefail
cd "$(dirname "$0")/.."
CLI=${1:-build/cli/tpg-explain}
STUDY=${2:-build/study}
OUT=${3:-build/improved}
SEEDS=${SEEDS:-1 2 3}
GENERATIONS=${GENERATIONS:-400}
THREADS=${THREADS:-$(nproc)}
SETUPS=${SETUPS:-static50 static100 dynamic}
PARAMS=examples/params/study_best.json
mkdir -p "$OUT/agents" "$OUT/logs" "$OUT/checkpoints"

accuracy() { tail -n 1 "$1" | awk '{print $2+0}'; }

for setup in $SETUPS; do
  best_seed=""; best_acc=-1
  for seed in $SEEDS; do
    ck="$OUT/checkpoints/$setup-$seed"
    study_ck="$STUDY/tpg-explain/checkpoints/$setup-1/checkpoint.cbor"  # reproduce_study.sh's seed 1
    if [ "$seed" = 1 ] && [ -f "$study_ck" ] && [ ! -f "$ck/checkpoint.cbor" ]; then
      mkdir -p "$ck" && cp "$study_ck" "$ck/"
    fi
    start=$(date +%s)
    "$CLI" train --env "examples/envs/$setup.json" --params "$PARAMS" --seed "$seed" --threads "$THREADS" \
      --generations "$GENERATIONS" --checkpoint "$ck" --resume -o "$OUT/agents/$setup-$seed.json" \
      --json > "$OUT/logs/$setup-$seed.jsonl" 2> "$OUT/logs/$setup-$seed.log"
    echo "$setup seed $seed: $(( $(date +%s) - start )) s" >> "$OUT/logs/wall_times.txt"
    "$CLI" eval "$OUT/agents/$setup-$seed.json" --env "examples/envs/$setup.json" --seeds 1000..1099 \
      > "$OUT/logs/$setup-$seed.validation.txt"
    acc=$(accuracy "$OUT/logs/$setup-$seed.validation.txt")
    echo "$setup seed $seed: validation accuracy $acc%" | tee -a "$OUT/logs/selection.txt" >&2
    if awk -v a="$acc" -v b="$best_acc" 'BEGIN{exit !(a > b)}'; then best_acc=$acc; best_seed=$seed; fi
  done
  cp "$OUT/agents/$setup-$best_seed.json" "$OUT/agents/$setup.json"
  echo "$setup: kept seed $best_seed (validation $best_acc%)" | tee -a "$OUT/logs/selection.txt" >&2
done

for pair in static50:static50 static100:static100 static50:static100 static100:static50 dynamic:dynamic; do
  agent=${pair%%:*}; env=${pair##*:}
  [ -f "$OUT/agents/$agent.json" ] || continue
  "$CLI" eval "$OUT/agents/$agent.json" --env "examples/envs/$env.json" --seeds 0..99 > "$OUT/logs/eval_${agent}_on_${env}.txt"
  echo "$agent on $env: $(tail -n 1 "$OUT/logs/eval_${agent}_on_${env}.txt")"
done
