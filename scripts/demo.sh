#!/usr/bin/env bash
# The README's first command: install, build, describe the built-in default scene and render it
# to out/demo.png with shadow-test culling by the per-triangle visibility classes (issue 20).
# The summary says what culling did: shadow tests decided without a ray, wrong decisions
# (every decided test is traced again to check) and the shadow phase's time with and without
# culling. The classes' preprocess (depth 5) takes about half a minute on the city on 2 cores
# and decides most of its tests (docs/lvb.md); the leaf bits of the paper decide well under 1%
# of them here (`--lvb paper`, docs/lvb.md "Findings").
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$root/scripts/build.sh" "$root/build"
mkdir -p "$root/out"
"$root/build/bin/lvbrt" info builtin:city
"$root/build/bin/lvbrt" render builtin:city --width 960 --height 540 -o "$root/out/demo.png" \
  --lvb classes --lvb-verify --lvb-baseline
