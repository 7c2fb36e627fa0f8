#!/usr/bin/env bash
# The curriculum protocol (docs/results.md, "curriculum" rows): train on SETUP starting from the
# population of an earlier run's checkpoint (`train --init-population`, docs/training.md) instead
# of a random graph, for several run seeds; keep the run with the best accuracy on VALIDATION
# forests (VALIDATION_SEEDS, never the evaluation seeds) and evaluate it on the study's forests 0..99.
#
#   FROM=CHECKPOINT SETUP=static100 examples/curriculum_agents.sh [CLI] [OUT_DIR]
#
# FROM: checkpoint.cbor of the run to start from (e.g. the improved protocol's
#   build/improved/checkpoints/static50-1/checkpoint.cbor), or several separated by spaces to
#   merge their populations (island model, docs/training.md); empty: GEGELATI's random graph;
# SETUP (default static100), SEEDS (default "1 2 3"), GENERATIONS (default 250),
# THREADS (default: all cores; results do not depend on it), TAG (default: SETUP-curriculum),
# PARAMS (default examples/params/study_best.json; examples/params/study_best_validation.json
#   keeps each run's root by its own validation forests, docs/training.md),
# VALIDATION_SEEDS (default 1000..1099): the forests that choose among the runs,
# SELECT_SEEDS (default none): forests on which `tpg-explain select` first chooses each run's
#   agent among the roots of its final population (instead of the root the run kept); keep them
#   apart from VALIDATION_SEEDS and from the evaluation forests 0..99,
# TEACHER (default none): a PPO model that shapes the training score (`train --teacher`,
#   docs/training.md), with TEACHER_WEIGHT (default: the command's, 50), or TEACHER_STATES (the
#   supervised form, `--teacher-states`) and TEACHER_EPSILON.
# Runs resume from their own checkpoints, so running again with a larger GENERATIONS continues
# them.
set -euo pipefail
cd "$(dirname "$0")/.."
CLI=${1:-build/cli/tpg-explain}
OUT=${2:-build/curriculum}
read -r -a FROM_LIST <<< "${FROM:-}"
INIT=()
[ ${#FROM_LIST[@]} -gt 0 ] && INIT=(--init-population "${FROM_LIST[@]}")
TEACH=()
[ -n "${TEACHER:-}" ] && TEACH=(--teacher "$TEACHER")
[ -n "${TEACHER_WEIGHT:-}" ] && TEACH+=(--teacher-weight "$TEACHER_WEIGHT")
[ -n "${TEACHER_STATES:-}" ] && TEACH+=(--teacher-states "$TEACHER_STATES")
[ -n "${TEACHER_EPSILON:-}" ] && TEACH+=(--teacher-epsilon "$TEACHER_EPSILON")
SETUP=${SETUP:-static100}
SEEDS=${SEEDS:-1 2 3}
GENERATIONS=${GENERATIONS:-250}
THREADS=${THREADS:-$(nproc)}
TAG=${TAG:-$SETUP-curriculum}
VALIDATION_SEEDS=${VALIDATION_SEEDS:-1000..1099}
PARAMS=${PARAMS:-examples/params/study_best.json}
mkdir -p "$OUT/agents" "$OUT/logs" "$OUT/checkpoints"

best_seed=""; best_acc=-1
for seed in $SEEDS; do
  run="$TAG-$seed"
  start=$(date +%s)
  "$CLI" train --env "examples/envs/$SETUP.json" --params "$PARAMS" --seed "$seed" --threads "$THREADS" \
    --generations "$GENERATIONS" --checkpoint "$OUT/checkpoints/$run" --resume "${INIT[@]}" "${TEACH[@]}" \
    -o "$OUT/agents/$run.json" --json > "$OUT/logs/$run.jsonl" 2> "$OUT/logs/$run.log"
  echo "$run: $(( $(date +%s) - start )) s, $THREADS threads" >> "$OUT/logs/wall_times.txt"
  if [ -n "${SELECT_SEEDS:-}" ]; then
    "$CLI" select "$OUT/checkpoints/$run/checkpoint.cbor" --env "examples/envs/$SETUP.json" \
      --seeds "$SELECT_SEEDS" --threads "$THREADS" -o "$OUT/agents/$run.json" > "$OUT/logs/$run.select.txt"
  fi
  "$CLI" eval "$OUT/agents/$run.json" --env "examples/envs/$SETUP.json" --seeds "$VALIDATION_SEEDS" \
    > "$OUT/logs/$run.validation.txt"
  acc=$(tail -n 1 "$OUT/logs/$run.validation.txt" | awk '{print $2+0}')
  echo "$run: validation accuracy $acc%" | tee -a "$OUT/logs/selection.txt" >&2
  if awk -v a="$acc" -v b="$best_acc" 'BEGIN{exit !(a > b)}'; then best_acc=$acc; best_seed=$seed; fi
done
cp "$OUT/agents/$TAG-$best_seed.json" "$OUT/agents/$TAG.json"
echo "$TAG: kept seed $best_seed (validation $best_acc%)" | tee -a "$OUT/logs/selection.txt" >&2
# The kept agent on the study's forests 0..99 of the three forests; a variant setup (e.g.
# dynamic_previous_scan, whose agents read 144 inputs) on its own forest only.
envs="static50 static100 dynamic"
case $SETUP in static50 | static100 | dynamic) ;; *) envs=$SETUP ;; esac
for env in $envs; do
  "$CLI" eval "$OUT/agents/$TAG.json" --env "examples/envs/$env.json" --seeds 0..99 > "$OUT/logs/eval_${TAG}_on_$env.txt"
  echo "$TAG on $env: $(tail -n 1 "$OUT/logs/eval_${TAG}_on_$env.txt")"
done
