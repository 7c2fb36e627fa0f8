#!/usr/bin/env bash
# The point of no return of every collision of an agent (docs/results.md, "Where collisions are
# lost"): each collision episode of SEEDS is traced and `tpg-explain whatif` run on it, once with
# each alternative taken for one step and once held for HOLD steps; prints a Markdown table.
#
#   examples/whatif_collisions.sh [CLI] [AGENT] [ENV.json] [OUT_DIR]
#
# CLI defaults to build/cli/tpg-explain, AGENT to examples/agents/dynamic.json, ENV to
# examples/envs/dynamic.json; OUT_DIR (default: a temporary folder, removed) keeps the traces and
# whatif documents. SEEDS (default 0..99), HOLD (default 10), THREADS (default: all cores).
set -euo pipefail
cd "$(dirname "$0")/.."
CLI=${1:-build/cli/tpg-explain}
AGENT=${2:-examples/agents/dynamic.json}
ENV=${3:-examples/envs/dynamic.json}
SEEDS=${SEEDS:-0..99}
HOLD=${HOLD:-10}
THREADS=${THREADS:-$(nproc)}
if [ -n "${4:-}" ]; then
  OUT=$4
  mkdir -p "$OUT"
else
  OUT=$(mktemp -d)
  trap 'rm -rf "$OUT"' EXIT
fi

# One line per episode: seed outcome steps (from eval --episodes-csv).
"$CLI" eval "$AGENT" --env "$ENV" --seeds "$SEEDS" --threads "$THREADS" \
  --episodes-csv "$OUT/episodes.csv" >/dev/null
mapfile -t collisions < <(awk -F, 'NR > 1 && $2 == "collision" { print $1 " " $4 }' "$OUT/episodes.csv")

# "S", "<= S", "none" or "beyond the range" | last rescue | last goal step, from whatif's text.
summary() {
  awk '
    /^point of no return: step / { p = $6; if ($7 == "or") p = "<= " p }
    /^point of no return: none/ { p = "none" }
    /^point of no return: after/ { p = "beyond the range" }
    /^last rescue: step / { sub(/^last rescue: step /, ""); sub(/, action [0-9]+ /, ": ");
                            sub(/ after .*/, ""); gsub(/"/, ""); r = $0 }
    /^last step from which/ { g = $NF }
    END { printf "%s | %s | %s", p, (r == "" ? "-" : r), (g == "none" ? "-" : g) }' "$1"
}

echo "| seed | steps | point of no return (hold 1) | last rescue (hold 1) | last goal step (hold 1) | point of no return (hold $HOLD) | last rescue (hold $HOLD) | last goal step (hold $HOLD) | whatif s (hold 1 / $HOLD) |"
echo "|---|---|---|---|---|---|---|---|---|"
for line in "${collisions[@]}"; do
  read -r seed steps <<<"$line"
  trace="$OUT/trace_$seed.json"
  "$CLI" trace "$AGENT" --env "$ENV" --seed "$seed" -o "$trace" >/dev/null
  row="| $seed | $steps"
  times=""
  for hold in 1 "$HOLD"; do
    text="$OUT/whatif_${seed}_hold$hold.txt"
    start=$EPOCHREALTIME
    "$CLI" whatif "$trace" "$AGENT" --hold "$hold" --threads "$THREADS" --quiet \
      -o "$OUT/whatif_${seed}_hold$hold.json" >"$text"
    seconds=$(awk -v a="$start" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.2f", b - a }')
    row="$row | $(summary "$text")"
    times="$times${times:+ / }$seconds"
  done
  echo "$row | $times |"
done
