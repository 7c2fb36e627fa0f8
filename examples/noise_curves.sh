#!/usr/bin/env bash
# Robustness to sensor noise (docs/results.md, "Robustness to sensor noise"): accuracy of agents
# against Gaussian LiDAR noise and against beam dropout, each agent on its own forest, as
# `tpg-explain eval --lidar-noise SIGMA --dropout P` measures it; the pictures are drawn by
# `tpg-explain plot noise` (render/line_chart).
#
#   examples/noise_curves.sh [CLI] [OUT_DIR] [LABEL=AGENT:ENV.json ...]
#
# CLI defaults to build/cli/tpg-explain, OUT_DIR to docs/. Without agents: the bundled TPG agents
# examples/agents/{static50,static100,dynamic}.json and every bundled PPO model
# examples/agents/ppo_{static50,static100,dynamic}.json that exists, each on the forest of its
# name. Writes OUT_DIR/noise_sigma.svg and .json, OUT_DIR/noise_dropout.svg and .json, and prints
# both tables (Markdown). SEEDS (default 0..99), THREADS (default: all cores), SIGMAS, DROPOUTS.
set -euo pipefail
cd "$(dirname "$0")/.."
CLI=${1:-build/cli/tpg-explain}
OUT=${2:-docs}
shift $(( $# < 2 ? $# : 2 ))
SEEDS=${SEEDS:-0..99}
THREADS=${THREADS:-$(nproc)}
SIGMAS=${SIGMAS:-0,0.025,0.05,0.1,0.15,0.2,0.3,0.5}
DROPOUTS=${DROPOUTS:-0,0.02,0.05,0.1,0.2,0.3,0.5}

SERIES=("$@")
if [ ${#SERIES[@]} -eq 0 ]; then
  for setup in static50 static100 dynamic; do
    [ -f "examples/agents/$setup.json" ] && SERIES+=("$setup=examples/agents/$setup.json:examples/envs/$setup.json")
  done
  for setup in static50 static100 dynamic; do
    [ -f "examples/agents/ppo_$setup.json" ] && SERIES+=("ppo_$setup=examples/agents/ppo_$setup.json:examples/envs/$setup.json")
  done
fi
mkdir -p "$OUT"

echo "Accuracy (mean final y) on seeds $SEEDS against Gaussian noise on every beam (sigma in m, clipped to [0, range]), no dropout:"
"$CLI" plot noise "${SERIES[@]}" --sigma "$SIGMAS" --seeds "$SEEDS" --threads "$THREADS" \
  --title "Accuracy against LiDAR noise (seeds $SEEDS)" \
  -o "$OUT/noise_sigma.svg" --json "$OUT/noise_sigma.json" 2>/dev/null
echo
echo "The same against beam dropout (probability per beam and step that it reads nothing in range), no noise:"
"$CLI" plot noise "${SERIES[@]}" --dropout "$DROPOUTS" --seeds "$SEEDS" --threads "$THREADS" \
  --title "Accuracy against LiDAR beam dropout (seeds $SEEDS)" \
  -o "$OUT/noise_dropout.svg" --json "$OUT/noise_dropout.json" 2>/dev/null
