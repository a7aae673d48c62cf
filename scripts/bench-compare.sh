#!/usr/bin/env bash
# Compares simulator benchmark binaries on a noisy machine: N rounds, each running every
# binary once in turn (so slow stretches of the VM hit all of them alike), then the minimum
# time per benchmark and binary. Usage:
#   scripts/bench-compare.sh N OLD_BENCH NEW_BENCH [...]
#   (for example build-old/bench/lvbrt_bench_sim_mem build/bench/lvbrt_bench_sim_mem)
# FILTER (default '(Stream|Random|Local)Simulate') picks the benchmarks.
set -euo pipefail
n=${1:?usage: bench-compare.sh N BENCH...}
shift
[ $# -ge 1 ] || { echo "bench-compare.sh: give at least one benchmark binary" >&2; exit 2; }
filter=${FILTER:-'(Stream|Random|Local)Simulate'}
out=$(mktemp)
trap 'rm -f "$out"' EXIT
for _ in $(seq "$n"); do
  for b in "$@"; do
    "$b" --benchmark_filter="$filter" --benchmark_format=csv 2>/dev/null | grep '^"BM_' |
      awk -F, -v bin="$b" '{ gsub(/"/, "", $1); print bin "," $1 "," $4 }' >>"$out"
  done
done
# Column 4 of Google Benchmark's CSV is the CPU time in the benchmark's unit (ms here).
awk -F, '{ k = $2 "  " $1; if (!(k in m) || $3 < m[k]) m[k] = $3 }
         END { for (k in m) printf "%-60s %10.2f\n", k, m[k] }' "$out" | sort
