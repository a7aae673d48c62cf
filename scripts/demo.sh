#!/usr/bin/env bash
# The README's first command: install, build, describe the built-in default scene and render it
# to out/demo.png.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$root/scripts/build.sh" "$root/build"
"$root/build/bin/lvbrt" info builtin:city
"$root/build/bin/lvbrt" render builtin:city --width 960 --height 540 -o "$root/out/demo.png"
