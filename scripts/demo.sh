#!/usr/bin/env bash
# The README's first command: install, build, describe the built-in default scene and render it
# to out/demo.png with LVB shadow-test culling on. The summary says what culling did: shadow
# tests decided without a ray, wrong decisions (every culled test is traced again to check)
# and the shadow phase's time with and without culling.
#
# The city's leaves rarely see a light unobstructed, so its leaf bits decide well under 1% of
# the tests (docs/lvb.md, "Findings"); tight leaf boxes (the default) are the bounds that cull
# anything at all here, and paper mode is the one that decides without any ray.
# TODO(per-triangle visibility classes, issue 20): the classes exist (`lvbrt classes`: at depth
# 3 they prove 70-85% of the city's lit-side area lit or shadowed) and `render --lvb classes`
# culls with them, but their preprocess takes 16 s (depth 0) to 47 s (depth 3) on the city on
# 2 cores. Once it is fast, render the city with them here instead of the leaf bits.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$root/scripts/build.sh" "$root/build"
mkdir -p "$root/out"
"$root/build/bin/lvbrt" info builtin:city
"$root/build/bin/lvbrt" render builtin:city --width 960 --height 540 -o "$root/out/demo.png" \
  --lvb paper --lvb-bounds tight --lvb-verify --lvb-baseline
