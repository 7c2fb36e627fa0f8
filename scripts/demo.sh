#!/usr/bin/env bash
# `make demo`: the main job on the bundled defaults. Evaluates the bundled static50 agent with
# the study's metrics, traces one episode, explains its most fragile decision, and writes the
# HTML decision report of that episode, with the bundled PPO model's view of the same steps.
set -euo pipefail
cd "$(dirname "$0")/.."
CLI=${1:-build/cli/tpg-explain}
OUT=${DEMO_DIR:-build/demo}
AGENT=examples/agents/static50.json
ENV=examples/envs/static50.json
SEED=${DEMO_SEED:-3}
mkdir -p "$OUT"

echo "== The bundled agent on the study's 100 evaluation forests (seeds 0..99)"
"$CLI" eval "$AGENT" --env "$ENV" --seeds 0..99

if "$CLI" trace --help > /dev/null 2>&1; then
  echo; echo "== One episode traced (seed $SEED)"
  "$CLI" trace "$AGENT" --env "$ENV" --seed "$SEED" -o "$OUT/trace.json"
  "$CLI" trace --verify "$OUT/trace.json" "$AGENT"
fi
if "$CLI" why --help > /dev/null 2>&1; then
  echo; echo "== Why: the most fragile decision of the episode (full text in $OUT/why.txt)"
  "$CLI" why "$OUT/trace.json" --agent "$AGENT" -o "$OUT/why.json" > "$OUT/why.txt"
  head -n 40 "$OUT/why.txt"
fi
if "$CLI" report --help > /dev/null 2>&1; then
  echo; echo "== HTML decision report"
  "$CLI" report "$AGENT" --env "$ENV" --seed "$SEED" --compare examples/agents/ppo_static50.json \
    -o "$OUT/report"
  echo "open file://$(cd "$OUT/report" && pwd)/index.html"
fi
