#!/usr/bin/env bash
# Reproduces the study's TPG experiments (spec/protocol.md): trains static50, static100 and
# dynamic with the study's protocol (250 generations, its best params), evaluates each on its own
# forest and the two transfers, and writes docs/results.md beside the study's numbers.
#
#   examples/reproduce_study.sh [CLI] [OUT_DIR]
#
# CLI defaults to build/cli/tpg-explain, OUT_DIR to build/study. Set SEED (default 1), THREADS
# (default: all cores), GENERATIONS (default: the params file's 250). The trained agents are
# written to OUT_DIR/agents/; copy them to examples/agents/ to make them the bundled defaults.
set -euo pipefail
cd "$(dirname "$0")/.."
CLI=${1:-build/cli/tpg-explain}
OUT=${2:-build/study}
SEED=${SEED:-1}
THREADS=${THREADS:-$(nproc)}
PARAMS=examples/params/study_best.json
GEN_ARGS=()
[ -n "${GENERATIONS:-}" ] && GEN_ARGS=(--generations "$GENERATIONS")
mkdir -p "$OUT/agents" "$OUT/logs" "$OUT/eval"

declare -A WALL
for setup in static50 static100 dynamic; do
  echo "== training $setup (seed $SEED, $THREADS threads)" >&2
  start=$(date +%s)
  "$CLI" train --env "examples/envs/$setup.json" --params "$PARAMS" --seed "$SEED" \
    --threads "$THREADS" --checkpoint "$OUT/checkpoints/$setup" --resume "${GEN_ARGS[@]}" \
    -o "$OUT/agents/$setup.json" --json > "$OUT/logs/$setup.jsonl" 2> "$OUT/logs/$setup.log"
  WALL[$setup]=$(( $(date +%s) - start ))
done

eval_one() {  # agent env -> "P%, D m" from eval's last line "accuracy: P% distance: D m"
  "$CLI" eval "$OUT/agents/$1.json" --env "examples/envs/$2.json" --seeds 0..99 \
    --episodes-csv "$OUT/eval/$1_on_$2.csv" > "$OUT/eval/$1_on_$2.txt"
  tail -n 1 "$OUT/eval/$1_on_$2.txt" | awk '{printf "%.0f%%, %s m\n", $2, $4}'
}

S50=$(eval_one static50 static50)
S100=$(eval_one static100 static100)
T50_100=$(eval_one static50 static100)
T100_50=$(eval_one static100 static50)
DYN=$(eval_one dynamic dynamic)
COMMIT=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)

cat > "$OUT/results_study_protocol.md" <<MD
### Study protocol (250 generations, examples/params/study_best.json, run seed $SEED)

Evaluated on forest seeds 0..99 (accuracy = share of episodes reaching the goal, distance =
average final y). Training seeds are derived from the run seed with the top bit set, so they never
meet the evaluation seeds. Commit $COMMIT, $THREADS threads, on $(nproc) cores.

| table | setting | study PPO | study TPG | tpg-explain TPG | training wall time |
|---|---|---|---|---|---|
| I | static50 | 93%, 21.10 m | 90%, 20.74 m | $S50 | ${WALL[static50]} s |
| I | static100 | 83%, 19.55 m | 92%, 20.71 m | $S100 | ${WALL[static100]} s |
| II | trained 50 -> evaluated 100 | 72%, 19.28 m | 53%, 16.71 m | $T50_100 | (static50 agent) |
| II | trained 100 -> evaluated 50 | 93%, 21.08 m | 97%, 21.57 m | $T100_50 | (static100 agent) |
| IV | dynamic | 83%, 20.42 m | 65%, 18.76 m | $DYN | ${WALL[dynamic]} s |
MD
cat "$OUT/results_study_protocol.md"

# With WRITE_DOCS=1, the table replaces the study-protocol section of docs/results.md.
if [ "${WRITE_DOCS:-0}" = 1 ]; then
  awk -v table="$OUT/results_study_protocol.md" '
    /<!-- study-protocol:begin -->/ { print; while ((getline line < table) > 0) print line; skip = 1; next }
    /<!-- study-protocol:end -->/ { skip = 0 }
    !skip { print }' docs/results.md > docs/results.md.tmp && mv docs/results.md.tmp docs/results.md
  echo "updated docs/results.md" >&2
fi
