#!/usr/bin/env bash
# Bounded fuzzing of the readers: runs each libFuzzer target (built with SBFDEM_FUZZ=ON, see
# README.md here) for SECONDS, one after the other, from the seed corpus, and fails on the first
# crash, hang (an input slower than 10 s), leak, sanitizer report, or an allocation above 2 GB.
#
#   tests/fuzz/run_fuzzers.sh BUILD_DIR SECONDS [WORK_DIR] [TARGET...]
#
# New corpus entries and crash inputs go to WORK_DIR (default BUILD_DIR/fuzz-work, never the
# source tree); each target's executions and coverage are printed at the end. With
# FUZZ_KEEP_GOING=1 a target runs on after a crash, hang or out-of-memory (libFuzzer's fork mode,
# one worker), collecting every crash input, for long campaigns; it still exits 1 if any was found.
# With FUZZ_RUNS=N a target stops after N executions (or SECONDS, whichever comes first), and the
# wall time of each target is printed with its executions. FUZZ_TIMEOUT (default 10 s) is the
# time one input may take before it counts as a hang (the element reader builds and solves the
# element: its largest admitted elements take longer under the sanitizers).
set -euo pipefail
build=${1:?usage: run_fuzzers.sh BUILD_DIR SECONDS [WORK_DIR] [TARGET...]}
seconds=${2:?usage: run_fuzzers.sh BUILD_DIR SECONDS [WORK_DIR] [TARGET...]}
work=${3:-$build/fuzz-work}
shift $(( $# < 3 ? $# : 3 ))
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(run element biaxial crush)
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
summary=()
for t in "${targets[@]}"; do
  mkdir -p "$work/$t"
  log="$work/$t.log"
  echo "=== fuzz_$t for $seconds s (log: $log)"
  status=0
  keep_going=()
  [ "${FUZZ_KEEP_GOING:-0}" = 1 ] && keep_going=(-fork=1 -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=1)
  runs=()
  [ -n "${FUZZ_RUNS:-}" ] && runs=(-runs="$FUZZ_RUNS")
  start=$(date +%s)
  "$build/tests/fuzz/fuzz_$t" "$work/$t" "$here/corpus/$t" -dict="$here/json.dict" "${keep_going[@]}" "${runs[@]}" \
    -max_total_time="$seconds" -max_len=8192 -timeout="${FUZZ_TIMEOUT:-10}" -rss_limit_mb=2048 -malloc_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$work/$t-" >"$log" 2>&1 || status=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  if [ ${#keep_going[@]} -gt 0 ]; then  # fork mode: "#<executions>: cov: ... crash: a/b/c ..."
    execs=$(sed -n 's/^#\([0-9]*\): cov:.*/\1/p' "$log" | tail -n 1)
    found=$(find "$work" -maxdepth 1 -name "$t-*" -type f | wc -l)
    [ "$found" -eq 0 ] || status=1
  fi
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -n 1 || true)
  summary+=("$(printf '%-8s %12s executions in %6d s  %-10s exit %d' "$t" "${execs:-?}" "$(( $(date +%s) - start ))" "$cov" "$status")")
  if [ "$status" -ne 0 ]; then
    tail -n 60 "$log" >&2
    echo "fuzz_$t failed (exit $status); the input is in $work/$t-*" >&2
    printf '%s\n' "${summary[@]}"
    exit 1
  fi
done
printf '%s\n' "${summary[@]}"
