#!/usr/bin/env bash
# The sweep of examples/sweep.sh as a Slurm job array: one array task per (params file, seed),
# each an MPI job of --ntasks processes with --cpus-per-task threads each. Submit from the
# repository's root, after `make build` on a node that sees the same file system:
#
#   sbatch --array=0-4 examples/slurm/sweep.sbatch                 # seeds 1..5, study params
#   PARAMS="a.json b.json" SEEDS="1 2 3" sbatch --array=0-5 examples/slurm/sweep.sbatch
#   examples/slurm/collect.sh build/sweep                          # the table, once all are done
#
# Task k takes params file k / (number of seeds) and seed k % (number of seeds). A task that is
# requeued or resubmitted resumes from its checkpoint; the agent is the same at any --ntasks.
#SBATCH --job-name=tpgx-sweep
#SBATCH --ntasks=4
#SBATCH --cpus-per-task=8
#SBATCH --time=04:00:00
#SBATCH --output=build/sweep/slurm-%A_%a.out
set -euo pipefail
CLI=${CLI:-build/cli/tpg-explain}
OUT=${OUT:-build/sweep}
SETUP=${SETUP:-static50}
read -r -a PARAMS_LIST <<< "${PARAMS:-examples/params/study_best.json}"
read -r -a SEED_LIST <<< "${SEEDS:-1 2 3 4 5}"
k=${SLURM_ARRAY_TASK_ID:?run with sbatch --array}
params=${PARAMS_LIST[$((k / ${#SEED_LIST[@]}))]}
seed=${SEED_LIST[$((k % ${#SEED_LIST[@]}))]}
name="$SETUP-$(basename "$params" .json)-$seed"
mkdir -p "$OUT/agents" "$OUT/checkpoints" "$OUT/rows"
# srun starts the --ntasks processes as one MPI job (Open MPI reads Slurm's PMI).
srun "$CLI" train --env "examples/envs/$SETUP.json" --params "$params" --seed "$seed" \
  --threads "${SLURM_CPUS_PER_TASK:-1}" --checkpoint "$OUT/checkpoints/$name" --resume \
  -o "$OUT/agents/$name.json"
a=$("$CLI" eval "$OUT/agents/$name.json" --env "examples/envs/$SETUP.json" --seeds 0..99 --json |
  python3 -c 'import json,sys; s=json.load(sys.stdin); print(100*s["accuracy"], s["mean_final_y"], sep=",")')
h=$("$CLI" eval "$OUT/agents/$name.json" --env "examples/envs/$SETUP.json" --seeds 1000..1499 --json |
  python3 -c 'import json,sys; print(100*json.load(sys.stdin)["accuracy"])')
echo "$SETUP,$(basename "$params" .json),$seed,$a,$h" > "$OUT/rows/$name.csv"
