#!/usr/bin/env bash
# Runs each libFuzzer target for FUZZ_SECONDS on its seed corpora (docs/contributing.md).
# Usage: fuzz/run.sh [TARGET...]   (default: every fuzz_* program in $FUZZ_BUILD/fuzz)
# Seeds are read in place (examples/, the shared GEGELATI fixtures, fuzz/corpus/<target>/,
# fuzz/regressions/<target>/); new inputs go to $FUZZ_BUILD/corpus/<target>/ and crashing
# inputs to $FUZZ_BUILD/artifacts/<target>/. Exits non-zero if any target found a problem.
set -uo pipefail
cd "$(dirname "$0")/.."
FUZZ_BUILD=${FUZZ_BUILD:-build-fuzz}
FUZZ_SECONDS=${FUZZ_SECONDS:-60}
FIXTURES=${FIXTURES:-$(pwd)/../shared/fixtures/gegelati}

# Seed folders or files per target (missing ones are skipped).
seeds_for() {
  case "$1" in
    agent_json) echo "examples/agents" ;;
    train_params) echo "examples/params" ;;
    forest_config) echo "examples/envs" ;;
    gegelati_dot) echo "$FIXTURES/gegelati_best.dot $FIXTURES/gegelati_init.dot $FIXTURES/gegelati_full.dot" ;;
    observation_csv) echo "$FIXTURES/observations.csv $FIXTURES/init_lost_destinations.csv" ;;
    trace_json) echo "" ;;
    stats_json) echo "" ;;  # fuzz/corpus/stats_json/ (`stats` of the bundled static50 agent)
    run_table) echo "" ;;
    ppo_model) echo "examples/agents/ppo_static50.json" ;;
    ppo_config) echo "examples/ppo" ;;
    tpg_checkpoint) echo "" ;;  # fuzz/corpus/tpg_checkpoint/ (written by checkpoint_fuzz_setup's run)
    ppo_checkpoint) echo "" ;;
  esac
}

targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for exe in "$FUZZ_BUILD"/fuzz/fuzz_*; do
    [ -x "$exe" ] && targets+=("$(basename "$exe" | sed 's/^fuzz_//')")
  done
fi
[ ${#targets[@]} -gt 0 ] || { echo "no fuzz targets in $FUZZ_BUILD/fuzz" >&2; exit 1; }

status=0
summary=()
for t in "${targets[@]}"; do
  exe="$FUZZ_BUILD/fuzz/fuzz_$t"
  work="$FUZZ_BUILD/corpus/$t"
  artifacts="$FUZZ_BUILD/artifacts/$t"
  mkdir -p "$work" "$artifacts"
  # libFuzzer reads files only from corpus folders: single seed files are linked into one.
  files="$FUZZ_BUILD/seeds/$t"
  rm -rf "$files" && mkdir -p "$files"
  dirs=()
  for s in $(seeds_for "$t") "fuzz/corpus/$t" "fuzz/regressions/$t"; do
    if [ -d "$s" ]; then dirs+=("$s")
    elif [ -f "$s" ]; then ln -sf "$(realpath "$s")" "$files/"
    fi
  done
  dict=()
  [ -f "fuzz/dicts/$t.dict" ] && dict=("-dict=fuzz/dicts/$t.dict")
  log="$FUZZ_BUILD/fuzz_$t.log"
  echo "== fuzz_$t: ${FUZZ_SECONDS}s (log: $log)"
  "$exe" "$work" "$files" "${dirs[@]}" "${dict[@]}" -max_total_time="$FUZZ_SECONDS" \
    -timeout=10 -rss_limit_mb=2048 -max_len=262144 -print_final_stats=1 \
    -artifact_prefix="$artifacts/" >"$log" 2>&1
  rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  if [ $rc -ne 0 ]; then
    status=1
    summary+=("fuzz_$t: FAILED after ${execs:-?} executions, see $log and $artifacts/")
    tail -40 "$log"
  else
    summary+=("fuzz_$t: ${execs:-?} executions, no problem found")
  fi
done
printf '%s\n' "${summary[@]}"
exit $status
