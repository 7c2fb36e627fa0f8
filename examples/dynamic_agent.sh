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
#   4. three 400-generation moving-rows stages, from sharing runs 1, 3 and 6;
#   5. islands E: the five sharing populations and run 1's 400-generation stage, 300 generations
#      (run seed 113);
#   6. islands H: D's and E's final populations, 150 generations (run seed 117);
#   7. islands G: the five sharing populations and the three 400-generation stages, 150
#      generations (run seed 116);
#   8. islands I: H's and G's final populations, 300 generations, run seeds 118, 122 and 123;
#      each run's agent is the root of its final population with the best accuracy on forests
#      3000..3499 (`tpg-explain select`), forests no other step uses, and the kept agent is the
#      one of the three with the best accuracy on 1000..1499 (run seed 122's).
#
#   examples/dynamic_agent.sh [CLI] [OUT_DIR]
#
# CLI defaults to build/cli/tpg-explain, OUT_DIR to build/dynamic-agent (no spaces in it);
# THREADS (default: all cores) does not change the result. Writes OUT_DIR/dynamic.json, which is
# byte for byte examples/agents/dynamic.json. About an hour and a half on one core; every stage
# resumes from its checkpoints, so an interrupted run continues where it stopped.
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

echo "== 1/8: five fitness-sharing runs (dynamic forest, 250 generations each)" >&2
SETUP=dynamic SEEDS="1 2 3 5 6" TAG=dynamic-validation-sharing stage
sharing=()
for seed in 1 2 3 5 6; do sharing+=("$(checkpoint "dynamic-validation-sharing-$seed")"); done

echo "== 2/8: moving-rows stages from sharing runs 1, 3 and 6 (150 generations each)" >&2
stages=()
for seed in 1 3 6; do
  FROM=$(checkpoint "dynamic-validation-sharing-$seed") SETUP=dynamic_moving_rows SEEDS=$seed \
    GENERATIONS=150 TAG=moving-rows-sharing stage
  stages+=("$(checkpoint "moving-rows-sharing-$seed")")
done

echo "== 3/8: islands D (the five and the three stages, 150 generations, run seed 112)" >&2
FROM="${sharing[*]} ${stages[*]}" SETUP=dynamic SEEDS=112 GENERATIONS=150 \
  TAG=dynamic-sharing-islands stage

echo "== 4/8: moving-rows stages from sharing runs 1, 3 and 6 (400 generations each)" >&2
long_stages=()
for seed in 1 3 6; do
  FROM=$(checkpoint "dynamic-validation-sharing-$seed") SETUP=dynamic_moving_rows SEEDS=$seed \
    GENERATIONS=400 TAG=moving-rows-sharing-400 stage
  long_stages+=("$(checkpoint "moving-rows-sharing-400-$seed")")
done

echo "== 5/8: islands E (the five and run 1's 400-generation stage, 300 generations, seed 113)" >&2
FROM="${sharing[*]} $(checkpoint moving-rows-sharing-400-1)" SETUP=dynamic SEEDS=113 \
  GENERATIONS=300 TAG=dynamic-sharing-islands-e stage

echo "== 6/8: islands H (D and E, 150 generations, run seed 117)" >&2
FROM="$(checkpoint dynamic-sharing-islands-112) $(checkpoint dynamic-sharing-islands-e-113)" \
  SETUP=dynamic SEEDS=117 GENERATIONS=150 TAG=dynamic-sharing-islands-h stage

echo "== 7/8: islands G (the five and the 400-generation stages, 150 generations, run seed 116)" >&2
FROM="${sharing[*]} ${long_stages[*]}" SETUP=dynamic SEEDS=116 GENERATIONS=150 \
  TAG=dynamic-sharing-islands-g stage

echo "== 8/8: islands I (H and G, 300 generations, seeds 118 122 123), select on 3000..3499" >&2
FROM="$(checkpoint dynamic-sharing-islands-h-117) $(checkpoint dynamic-sharing-islands-g-116)" \
  SETUP=dynamic SEEDS="118 122 123" GENERATIONS=300 SELECT_SEEDS=3000..3499 \
  TAG=dynamic-sharing-islands-i stage
cp "$OUT/agents/dynamic-sharing-islands-i.json" "$OUT/dynamic.json"
echo "wrote $OUT/dynamic.json" >&2
