#!/usr/bin/env bash
# A sweep: every params file x every seed as an independent training run (one mpirun per run when
# RANKS > 1), each run's agent evaluated on the study's forests 0..99 and the held-out forests
# 1000..1499, the figures collected into one run table (docs/run-table-format.md) and summarised
# over seeds by `tpg-explain seed-stats` (median, interquartile mean, bootstrap intervals).
#
#   examples/sweep.sh [CLI] [OUT_DIR]
#
# CLI defaults to build/cli/tpg-explain, OUT_DIR to build/sweep. Settings:
#   SETUP        static50 | static100 | dynamic (default static50)
#   PARAMS       params files, space-separated (default examples/params/study_best.json)
#   SEEDS        run seeds (default "1 2 3 4 5")
#   RANKS        processes per run (default 1: no mpirun); THREADS per process (default: cores)
#   GENERATIONS  override nbGenerations; MPIRUN (default mpirun), MPIRUN_ARGS (extra options)
# Runs keep checkpoints in OUT_DIR/checkpoints/ and resume when the sweep is run again; finished
# runs are not trained again. On a Slurm cluster, examples/slurm/sweep.sbatch runs the same runs
# as a job array and examples/slurm/collect.sh makes the same table.
set -euo pipefail
cd "$(dirname "$0")/.."
CLI=${1:-build/cli/tpg-explain}
OUT=${2:-build/sweep}
SETUP=${SETUP:-static50}
PARAMS=${PARAMS:-examples/params/study_best.json}
SEEDS=${SEEDS:-1 2 3 4 5}
RANKS=${RANKS:-1}
THREADS=${THREADS:-$(nproc)}
MPIRUN=${MPIRUN:-mpirun}
GEN_ARGS=()
[ -n "${GENERATIONS:-}" ] && GEN_ARGS=(--generations "$GENERATIONS")
mkdir -p "$OUT/agents" "$OUT/checkpoints" "$OUT/logs" "$OUT/rows"

# One run: train (resuming), evaluate, write its row of the run table.
run_one() {  # params_file seed
  local params=$1 seed=$2 name
  name="$SETUP-$(basename "$params" .json)-$seed"
  local agent="$OUT/agents/$name.json"
  if [ ! -f "$agent" ]; then
    local launch=()
    [ "$RANKS" -gt 1 ] && launch=("$MPIRUN" -n "$RANKS" ${MPIRUN_ARGS:-})
    echo "== $name (${RANKS} x ${THREADS})" >&2
    "${launch[@]}" "$CLI" train --env "examples/envs/$SETUP.json" --params "$params" \
      --seed "$seed" --threads "$THREADS" --checkpoint "$OUT/checkpoints/$name" --resume \
      "${GEN_ARGS[@]}" -o "$agent" > /dev/null 2> "$OUT/logs/$name.log"
  fi
  local a d h
  read -r a d < <("$CLI" eval "$agent" --env "examples/envs/$SETUP.json" --seeds 0..99 --json |
    python3 -c 'import json,sys; s=json.load(sys.stdin); print(100*s["accuracy"], s["mean_final_y"])')
  h=$("$CLI" eval "$agent" --env "examples/envs/$SETUP.json" --seeds 1000..1499 --json |
    python3 -c 'import json,sys; print(100*json.load(sys.stdin)["accuracy"])')
  echo "$SETUP,$(basename "$params" .json),$seed,$a,$d,$h" > "$OUT/rows/$name.csv"
}

for params in $PARAMS; do
  for seed in $SEEDS; do run_one "$params" "$seed"; done
done

{
  echo "# tpg-explain-runs 1"
  echo "setting,params,seed,accuracy_0_99,distance_0_99,accuracy_1000_1499"
  cat "$OUT"/rows/*.csv
} > "$OUT/runs.csv"
"$CLI" seed-stats "$OUT/runs.csv" | tee "$OUT/seed_stats.md"
