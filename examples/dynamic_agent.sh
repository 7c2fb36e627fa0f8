#!/usr/bin/env bash
# Rebuilds the bundled dynamic agent (examples/agents/dynamic.json) from nothing, the way
# docs/results.md (issue 22, "Islands of the sharing runs") made it, with
# examples/curriculum_agents.sh for every stage:
#   1. five fitness-sharing runs on the dynamic forest from a random graph (run seeds 1 2 3 5 6,
#      250 generations, examples/params/study_best_validation_576_roots_sharing.json);
#   2. three moving-rows stages: the populations of sharing runs 1, 3 and 6, each trained 150
#      generations more on the moving rows alone (examples/envs/dynamic_moving_rows.json);
#   3. islands: the eight final populations merged (in that order) and trained 150 generations on
#      the dynamic forest (run seed 112). Its kept root is the agent.
#
#   examples/dynamic_agent.sh [CLI] [OUT_DIR]
#
# CLI defaults to build/cli/tpg-explain, OUT_DIR to build/dynamic-agent; THREADS (default: all
# cores) does not change the result. Writes OUT_DIR/dynamic.json, which is byte for byte
# examples/agents/dynamic.json. About 35 minutes on one core; every stage resumes from its
# checkpoints, so an interrupted run continues where it stopped.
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

echo "== 1/3: five fitness-sharing runs (dynamic forest, 250 generations each)" >&2
SETUP=dynamic SEEDS="1 2 3 5 6" TAG=dynamic-validation-sharing stage
islands=()
for seed in 1 2 3 5 6; do islands+=("$(checkpoint "dynamic-validation-sharing-$seed")"); done

echo "== 2/3: moving-rows stages from sharing runs 1, 3 and 6 (150 generations each)" >&2
for seed in 1 3 6; do
  FROM=$(checkpoint "dynamic-validation-sharing-$seed") SETUP=dynamic_moving_rows SEEDS=$seed \
    GENERATIONS=150 TAG=moving-rows-sharing stage
  islands+=("$(checkpoint "moving-rows-sharing-$seed")")
done

echo "== 3/3: islands of the eight populations (dynamic forest, 150 generations, run seed 112)" >&2
FROM="${islands[*]}" SETUP=dynamic SEEDS=112 GENERATIONS=150 TAG=dynamic-sharing-islands stage
cp "$OUT/agents/dynamic-sharing-islands-112.json" "$OUT/dynamic.json"
echo "wrote $OUT/dynamic.json" >&2
