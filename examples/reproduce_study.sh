#!/usr/bin/env bash
# Reproduces the study's TPG experiments (spec/protocol.md): trains static50, static100 and
# dynamic with the study's protocol (250 generations, its best params) for each run seed,
# evaluates each agent on its own forest and the transfers, on the study's forests 0..99 and on
# 1000..1499, and writes the tables beside the study's numbers, with statistics over seeds.
#
#   examples/reproduce_study.sh [CLI] [OUT_DIR]
#
# CLI defaults to build/cli/tpg-explain, OUT_DIR to build/study. Environment:
#   SEEDS        run seeds (default: $SEED, else 1), e.g. SEEDS="1 2 3 4 5"
#   MODE         evolution rules: tpg-explain (default, examples/params/study_best.json) or
#                gegelati-1.4 (GEGELATI 1.4.0's rules, examples/params/study_best_gegelati.json;
#                docs/training.md)
#   THREADS      worker threads (default: all cores; results do not depend on it)
#   GENERATIONS  overrides the params file's 250
#   SETUPS       default "static50 static100 dynamic"
#   WRITE_DOCS=1 with one seed of the default mode: the table replaces the study-protocol
#                section of docs/results.md
# A run already finished (its agent exists) is not trained again; an interrupted one resumes
# from its checkpoint. Output, per mode and seed: OUT_DIR/MODE/agents/SETUP-SEED.json,
# checkpoints/SETUP-SEED/, logs/, eval/; OUT_DIR/MODE/runs.csv and train_times.csv (run tables,
# docs/run-table-format.md) and OUT_DIR/MODE/results.md (the tables and `seed-stats` of both).
set -euo pipefail
cd "$(dirname "$0")/.."
CLI=${1:-build/cli/tpg-explain}
OUT_ROOT=${2:-build/study}
SEEDS=${SEEDS:-${SEED:-1}}
MODE=${MODE:-tpg-explain}
THREADS=${THREADS:-$(nproc)}
SETUPS=${SETUPS:-static50 static100 dynamic}
case "$MODE" in
  tpg-explain) PARAMS=examples/params/study_best.json ;;
  gegelati-1.4) PARAMS=examples/params/study_best_gegelati.json ;;
  *) echo "MODE: '$MODE' is neither tpg-explain nor gegelati-1.4" >&2; exit 2 ;;
esac
GEN_ARGS=()
[ -n "${GENERATIONS:-}" ] && GEN_ARGS=(--generations "$GENERATIONS")
OUT=$OUT_ROOT/$MODE
mkdir -p "$OUT/agents" "$OUT/logs" "$OUT/eval"

# Evaluations: agent setting -> forest setting. Own forest first, then the transfers.
PAIRS="static50:static50 static100:static100 dynamic:dynamic static50:static100 static100:static50 dynamic:static50 dynamic:static100"
RANGES="0..99 1000..1499"

train_one() {  # setup seed
  local setup=$1 seed=$2 agent="$OUT/agents/$1-$2.json" log="$OUT/logs/$1-$2"
  [ -f "$agent" ] && return 0
  echo "== training $setup, seed $seed, $MODE ($THREADS threads)" >&2
  local start; start=$(date +%s)
  "$CLI" train --env "examples/envs/$setup.json" --params "$PARAMS" --seed "$seed" \
    --threads "$THREADS" --checkpoint "$OUT/checkpoints/$setup-$seed" --resume "${GEN_ARGS[@]}" \
    -o "$agent" --json >> "$log.jsonl" 2>> "$log.log"
  echo "$setup,$MODE,$seed,$(( $(date +%s) - start ))" >> "$OUT/logs/train_times.part"
}

eval_one() {  # agent-setup env-setup seed range -> "accuracy distance" (accuracy in %)
  local file="$OUT/eval/$1-$3_on_$2_$4.txt"
  [ -s "$file" ] || "$CLI" eval "$OUT/agents/$1-$3.json" --env "examples/envs/$2.json" \
    --seeds "$4" --threads "$THREADS" > "$file"
  tail -n 1 "$file" | awk '{printf "%s %s\n", $2+0, $4}'
}

for seed in $SEEDS; do
  for setup in $SETUPS; do train_one "$setup" "$seed"; done
done

{
  echo "# tpg-explain-runs 1"
  echo "setting,mode,seed,accuracy_0_99,distance_0_99,accuracy_1000_1499,distance_1000_1499"
  for pair in $PAIRS; do
    agent=${pair%%:*}; env=${pair##*:}
    [[ " $SETUPS " == *" $agent "* ]] || continue
    name=$agent; [ "$agent" = "$env" ] || name="$agent->$env"
    for seed in $SEEDS; do
      line="$name,$MODE,$seed"
      for range in $RANGES; do
        read -r acc dist <<< "$(eval_one "$agent" "$env" "$seed" "$range")"
        line="$line,$acc,$dist"
      done
      echo "$line"
    done
  done
} > "$OUT/runs.csv"
{
  echo "# tpg-explain-runs 1"
  echo "setting,mode,seed,train_seconds"
  # The last wall time recorded for each run (a resumed run adds only its own part).
  if [ -f "$OUT/logs/train_times.part" ]; then
    awk -F, '{ key = $1 "," $2 "," $3; sum[key] += $4; if (!(key in seen)) { seen[key] = 1; order[++n] = key } }
             END { for (i = 1; i <= n; ++i) print order[i] "," sum[order[i]] }' "$OUT/logs/train_times.part"
  fi
} > "$OUT/train_times.csv"

COMMIT=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
{
  echo "### Study protocol, $MODE rules, run seeds $SEEDS"
  echo
  echo "250 generations (unless GENERATIONS was set), $PARAMS; accuracy in %, distance = average"
  echo "final y in metres, on the study's forests 0..99 and on 1000..1499. Commit $COMMIT,"
  echo "$THREADS threads, $(nproc) cores. Study (spec/protocol.md): static50 90%, static100 92%,"
  echo "50 -> 100 53%, 100 -> 50 97%, dynamic 65% (TPG); PPO 93 / 83 / 72 / 93 / 83%."
  echo
  echo "#### Every run"
  echo
  echo "| setting | seed | 0..99 | 1000..1499 |"
  echo "|---|---|---|---|"
  tail -n +3 "$OUT/runs.csv" | awk -F, '{printf "| %s | %s | %s%%, %s m | %s%%, %s m |\n", $1, $3, $4, $5, $6, $7}'
  echo
  echo "#### Over seeds (tpg-explain seed-stats)"
  echo
  "$CLI" seed-stats "$OUT/runs.csv" | tail -n +3
  echo
  "$CLI" seed-stats "$OUT/train_times.csv" | tail -n +3
} > "$OUT/results.md"
cat "$OUT/results.md"

# With WRITE_DOCS=1 (one seed, default rules), the single-run table replaces the
# study-protocol section of docs/results.md, as before seeds and modes existed.
if [ "${WRITE_DOCS:-0}" = 1 ]; then
  set -- $SEEDS
  if [ $# -ne 1 ] || [ "$MODE" != tpg-explain ]; then
    echo "WRITE_DOCS=1 needs one seed of the default rules" >&2; exit 2
  fi
  fig() { awk -F, -v s="$1" 'NR > 2 && $1 == s {printf "%.0f%%, %s m", $4, $5}' "$OUT/runs.csv"; }
  wall() { awk -F, -v s="$1" 'NR > 2 && $1 == s {print $4}' "$OUT/train_times.csv"; }
  table=$(mktemp)
  cat > "$table" <<MD
### Study protocol (250 generations, examples/params/study_best.json, run seed $1)

Evaluated on forest seeds 0..99 (accuracy = share of episodes reaching the goal, distance =
average final y). Training seeds are derived from the run seed with the top bit set, so they never
meet the evaluation seeds. Commit $COMMIT, $THREADS threads, on $(nproc) cores.

| table | setting | study PPO | study TPG | tpg-explain TPG | training wall time |
|---|---|---|---|---|---|
| I | static50 | 93%, 21.10 m | 90%, 20.74 m | $(fig static50) | $(wall static50) s |
| I | static100 | 83%, 19.55 m | 92%, 20.71 m | $(fig static100) | $(wall static100) s |
| II | trained 50 -> evaluated 100 | 72%, 19.28 m | 53%, 16.71 m | $(fig "static50->static100") | (static50 agent) |
| II | trained 100 -> evaluated 50 | 93%, 21.08 m | 97%, 21.57 m | $(fig "static100->static50") | (static100 agent) |
| IV | dynamic | 83%, 20.42 m | 65%, 18.76 m | $(fig dynamic) | $(wall dynamic) s |
MD
  awk -v table="$table" '
    /<!-- study-protocol:begin -->/ { print; while ((getline line < table) > 0) print line; skip = 1; next }
    /<!-- study-protocol:end -->/ { skip = 0 }
    !skip { print }' docs/results.md > docs/results.md.tmp && mv docs/results.md.tmp docs/results.md
  rm -f "$table"
  echo "updated docs/results.md" >&2
fi
