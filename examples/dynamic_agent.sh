#!/usr/bin/env bash
# Rebuilds the bundled dynamic agent (examples/agents/dynamic.json) from nothing, the way
# docs/results.md (issue 22, "Islands of the sharing runs") made it, with
# examples/curriculum_agents.sh for every stage:
#   1. five fitness-sharing runs on the dynamic forest from a random graph (run seeds 1 2 3 5 6,
#      250 generations, examples/params/study_best_validation_576_roots_sharing.json);
#   2. three moving-rows stages: the populations of sharing runs 1, 3 and 6, each trained 150
#      generations more on the moving rows alone (examples/envs/dynamic_moving_rows.json);
#   3. islands D: the five sharing populations and the three stages merged (in that order) and
#      trained 150 generations on the dynamic forest (run seed 112);
#   4. a 400-generation moving-rows stage from sharing run 1;
#   5. islands E: the five sharing populations and that stage, 300 generations (run seed 113);
#   6. islands H: D's and E's final populations, 150 generations (run seed 117); the agent is
#      the root of H's final population with the best accuracy on forests 3000..3499
#      (`tpg-explain select`), forests no other step uses.
#
#   examples/dynamic_agent.sh [CLI] [OUT_DIR]
#
# CLI defaults to build/cli/tpg-explain, OUT_DIR to build/dynamic-agent (no spaces in it);
# THREADS (default: all cores) does not change the result. Writes OUT_DIR/dynamic.json, which is
# byte for byte examples/agents/dynamic.json. About an hour on one core; every stage resumes from
# its checkpoints, so an interrupted run continues where it stopped.
set -euo pipefail
cd "$(dirname "$0")/.."
CLI=${1:-build/cli/tpg-explain}
OUT=${2:-build/dynamic-agent}
export PARAMS=examples/params/study_best_validation_576_roots_sharing.json
export VALIDATION_SEEDS=1000..1499
export THREADS=${THREADS:-$(nproc)}
unset FROM SEEDS GENERATIONS TAG SETUP SELECT_SEEDS TEACHER TEACHER_WEIGHT TEACHER_STATES \
  TEACHER_EPSILON
stage() { examples/curriculum_agents.sh "$CLI" "$OUT"; }
checkpoint() { echo "$OUT/checkpoints/$1/checkpoint.cbor"; }

echo "== 1/6: five fitness-sharing runs (dynamic forest, 250 generations each)" >&2
SETUP=dynamic SEEDS="1 2 3 5 6" TAG=dynamic-validation-sharing stage
sharing=()
for seed in 1 2 3 5 6; do sharing+=("$(checkpoint "dynamic-validation-sharing-$seed")"); done

echo "== 2/6: moving-rows stages from sharing runs 1, 3 and 6 (150 generations each)" >&2
stages=()
for seed in 1 3 6; do
  FROM=$(checkpoint "dynamic-validation-sharing-$seed") SETUP=dynamic_moving_rows SEEDS=$seed \
    GENERATIONS=150 TAG=moving-rows-sharing stage
  stages+=("$(checkpoint "moving-rows-sharing-$seed")")
done

echo "== 3/6: islands D (the five and the three stages, 150 generations, run seed 112)" >&2
FROM="${sharing[*]} ${stages[*]}" SETUP=dynamic SEEDS=112 GENERATIONS=150 \
  TAG=dynamic-sharing-islands stage

echo "== 4/6: a moving-rows stage from sharing run 1 (400 generations)" >&2
FROM=$(checkpoint dynamic-validation-sharing-1) SETUP=dynamic_moving_rows SEEDS=1 \
  GENERATIONS=400 TAG=moving-rows-sharing-400 stage

echo "== 5/6: islands E (the five and that stage, 300 generations, run seed 113)" >&2
FROM="${sharing[*]} $(checkpoint moving-rows-sharing-400-1)" SETUP=dynamic SEEDS=113 \
  GENERATIONS=300 TAG=dynamic-sharing-islands-e stage

echo "== 6/6: islands H (D and E, 150 generations, run seed 117), root chosen on 3000..3499" >&2
FROM="$(checkpoint dynamic-sharing-islands-112) $(checkpoint dynamic-sharing-islands-e-113)" \
  SETUP=dynamic SEEDS=117 GENERATIONS=150 SELECT_SEEDS=3000..3499 TAG=dynamic-sharing-islands-h \
  stage
cp "$OUT/agents/dynamic-sharing-islands-h-117.json" "$OUT/dynamic.json"
echo "wrote $OUT/dynamic.json" >&2
