#!/usr/bin/env bash
# Mutation check: applies each planted bug of tests/mutations/*.patch, one at a time, to a
# scratch copy of the working tree, rebuilds it (Release) and runs the CTest labels the patch
# names; a mutant is killed when a test fails. Prints one line per mutant and exits 1 when
# any survives (or does not build, or a patch no longer applies). Run by hand or nightly,
# not in .ci/run: its 24 mutants take about 32 min on 2 cores from a cold scratch folder,
# 10 min once it is built and ccache is warm (docs/DECISIONS.md "Tests").
#
# Usage: scripts/mutation-check.sh [NAME ...]     (default: every patch; NAME without .patch)
# Environment: LVBRT_MUTATION_DIR  scratch folder (default ${TMPDIR:-/tmp}/lvbrt-mutation-<id>);
#              kept between runs, so later runs rebuild only what a mutant touches
#              LVBRT_SCENES        shared scenes (default: ../shared/scenes beside the tree)
#              JOBS                build and test parallelism (default: nproc)
#              LVBRT_MUTATION_ALL  1: run each mutant's labels to the end and list every failing test
#
# The working tree is never written to: the sources are copied (changed files only, by
# checksum) into the scratch folder, the patch is applied there and reverted after the run,
# also on failure or interrupt, and the next run's copy restores any file left changed.
# Each patch starts with "Mutant: what it breaks" and "Labels: ctest labels" lines, then a
# unified diff against the repository root (patch -p1).
set -euo pipefail
# The whole script is one compound command, read before it runs: editing this file during a run
# (it lives in the tree it checks) cannot change the run.
{
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
jobs=${JOBS:-$(nproc)}
id=$(printf '%s' "$root" | cksum | cut -d' ' -f1)
scratch=${LVBRT_MUTATION_DIR:-${TMPDIR:-/tmp}/lvbrt-mutation-$id}
src="$scratch/src"
build="$scratch/build"
scenes=${LVBRT_SCENES:-$root/../shared/scenes}
scenes=$(cd "$scenes" 2>/dev/null && pwd || echo "$scenes")
mkdir -p "$src" "$build"

# Sync the working tree (tracked and untracked, not ignored) into the scratch copy. Files
# whose content differs are copied with a fresh modification time, so the build sees them
# as changed; files gone from the tree are removed from the copy.
files=$(mktemp)
applied=""
cleanup() {
  if [ -n "$applied" ]; then patch -s -p1 -R -d "$src" <"$applied" >/dev/null || true; fi
  rm -f "$files"
}
trap cleanup EXIT
trap 'exit 130' INT TERM
git -C "$root" ls-files -co --exclude-standard | sort >"$files"
while IFS= read -r f; do
  [ -f "$root/$f" ] || continue  # deleted in the working tree
  if ! cmp -s "$root/$f" "$src/$f"; then
    mkdir -p "$(dirname "$src/$f")"
    cp "$root/$f" "$src/$f"  # no -p: a fresh time stamp
  fi
done <"$files"
(cd "$src" && find . -type f ! -path './.git/*' | sed 's|^\./||' | sort) | comm -23 - "$files" |
  while IFS= read -r stale; do rm -f "$src/$stale"; done

# The patches are read from the copy, so editing them during a run changes nothing.
if [ $# -gt 0 ]; then
  patches=()
  for name in "$@"; do patches+=("$src/tests/mutations/${name%.patch}.patch"); done
else
  patches=("$src"/tests/mutations/*.patch)
fi
for p in "${patches[@]}"; do [ -f "$p" ] || { echo "no such mutant: $(basename "$p")" >&2; exit 2; }; done

generator=()
if command -v ninja >/dev/null 2>&1 && [ ! -f "$build/Makefile" ]; then generator=(-G Ninja); fi
# With ccache (optional, Debian package ccache) the rebuild after a revert is a cache hit, which
# halves the run time: every mutant's objects are otherwise compiled twice.
launcher=()
if command -v ccache >/dev/null 2>&1; then
  export CCACHE_DIR=${CCACHE_DIR:-$scratch/ccache}
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
cmake -S "$src" -B "$build" "${generator[@]}" "${launcher[@]}" -DCMAKE_BUILD_TYPE=Release -DLVBRT_BUILD_BENCH=OFF >/dev/null

label_regex() { printf '^(%s)$' "$(echo "$1" | tr ' ' '|')"; }
# The targets a mutant's labels need: each label's test binary (tests/CMakeLists.txt names them
# lvbrt_<label>_tests) and the CLI the tests run; the rest of the tree is not rebuilt for it.
build_targets() {  # labels -> 0 when they build
  local targets=(lvbrt_cli) l
  for l in $1; do targets+=("lvbrt_${l}_tests"); done
  cmake --build "$build" --parallel "$jobs" --target "${targets[@]}" >"$scratch/build.log" 2>&1
}
# A mutant's run stops at its first failing test; LVBRT_MUTATION_ALL=1 runs the labels to the
# end and names every test that fails (slower: the full labels for every mutant).
stop=(--stop-on-failure)
[ "${LVBRT_MUTATION_ALL:-0}" = 1 ] && stop=()
run_labels() {  # labels -> 0 when every test passes
  CI=true LVBRT_SCENES="$scenes" ctest --test-dir "$build" -L "$(label_regex "$1")" --parallel "$jobs" \
    --timeout 900 "${stop[@]}" --output-on-failure >"$scratch/last.log" 2>&1
}

start=$(date +%s)
echo "== baseline: build the unmutated copy and run every label the mutants name"
all_labels=$(sed -n 's/^Labels: //p' "${patches[@]}" | tr ' ' '\n' | sort -u | tr '\n' ' ' | sed 's/ $//')
cmake --build "$build" --parallel "$jobs" >"$scratch/build.log" 2>&1 || { tail -30 "$scratch/build.log"; exit 1; }
if ! run_labels "$all_labels"; then
  tail -40 "$scratch/last.log"
  echo "the unmutated tree fails its tests ($all_labels): fix that first" >&2
  exit 1
fi
echo "   labels $all_labels pass ($(($(date +%s) - start)) s)"

survived=0 broken=0 killed=0
for p in "${patches[@]}"; do
  name=$(basename "$p" .patch)
  labels=$(sed -n 's/^Labels: //p' "$p" | head -1)
  t0=$(date +%s)
  if ! patch -s -p1 --forward -d "$src" --dry-run <"$p" >/dev/null 2>&1; then
    printf '%-44s PATCH DOES NOT APPLY\n' "$name"
    broken=$((broken + 1))
    continue
  fi
  patch -s -p1 --forward -d "$src" <"$p"
  applied=$p
  if ! build_targets "$labels"; then
    result="DOES NOT BUILD (see $scratch/build.log)"
    broken=$((broken + 1))
  elif run_labels "$labels"; then
    result="SURVIVED ($labels all pass)"
    survived=$((survived + 1))
  else
    failing=$(grep -E '^\s*[0-9]+/[0-9]+ Test +#[0-9]+: .*(\*\*\*Failed|\*\*\*Timeout|Exception|SEGFAULT|Subprocess aborted)' \
      "$scratch/last.log" | sed -E 's/.*Test +#[0-9]+: ([^ ]+).*/\1/' | tr '\n' ' ' | sed 's/ $//')
    result="killed by ${failing:-a failing test} [$labels]"
    killed=$((killed + 1))
  fi
  patch -s -p1 -R -d "$src" <"$p"
  applied=""
  printf '%-44s %s (%d s)\n' "$name" "$result" $(($(date +%s) - t0))
done
# Leave the copy's build matching its (unmutated) sources for the next run.
cmake --build "$build" --parallel "$jobs" >"$scratch/build.log" 2>&1 || true
echo "== ${#patches[@]} mutants: $killed killed, $survived survived, $broken broken; $(($(date +%s) - start)) s in all"
[ "$survived" -eq 0 ] && [ "$broken" -eq 0 ]
exit
}
