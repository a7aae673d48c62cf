#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (build-fuzz/) and runs each for SECONDS (default 60),
# seeded with the committed test inputs. Any crash, leak, timeout or OOM fails the script.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seconds=${1:-60}
build_dir="$root/build-fuzz"
bash "$root/scripts/install-deps.sh"
cmake -S "$root" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER=clang++ -DLVBRT_FUZZ=ON -DLVBRT_NATIVE=OFF \
  -DLVBRT_BUILD_TESTS=OFF -DLVBRT_BUILD_BENCH=OFF >/dev/null
cmake --build "$build_dir" --parallel "$(nproc)" --target fuzz_aff fuzz_ply fuzz_obj fuzz_trace fuzz_sim_config fuzz_classes

# fuzz TARGET SEED_FILE...: runs fuzz_TARGET from a corpus of the seed files, with fuzz/TARGET.dict.
fuzz() {
  local target=$1
  shift
  local corpus
  corpus=$(mktemp -d)
  cp "$@" "$corpus/"
  echo "fuzz_$target: ${seconds}s"
  "$build_dir/fuzz/fuzz_$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -dict="$root/fuzz/$target.dict" \
    -max_len=65536 -print_final_stats=1 "$corpus" 2>&1 | tail -n 40
  rm -rf "$corpus"
}
data="$root/tests/data"
mapfile -t aff < <(find "$data" -type f \( -name '*.aff' -o -name '*.aff.txt' \))
mapfile -t ply < <(find "$data" -type f \( -name '*.ply' -o -name '*.ply.txt' \))
mapfile -t obj < <(find "$data" -type f \( -name '*.obj' -o -name '*.obj.txt' \))
mapfile -t trace < <(find "$data/sim" -type f -name '*_trace.*')
mapfile -t config < <(find "$root/configs" "$data/sim" "$root/tests/sim/identity" -type f -name '*.toml')
mapfile -t classes < <(find "$data/classes" -type f -name '*.classes')
fuzz aff "${aff[@]}"
fuzz ply "${ply[@]}"
fuzz obj "${obj[@]}"
fuzz trace "${trace[@]}"
fuzz sim_config "${config[@]}"
fuzz classes "${classes[@]}"
