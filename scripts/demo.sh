#!/usr/bin/env bash
# The README's first command: install, build, and run lvbrt on the built-in default scene.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$root/scripts/build.sh" "$root/build"
"$root/build/bin/lvbrt" info builtin:city
