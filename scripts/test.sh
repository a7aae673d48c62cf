#!/usr/bin/env bash
# The README's second command: install, build (Release, build/), and run every test.
# Shared scenes come from $LVBRT_SCENES (default ../shared/scenes beside the project).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$root/scripts/build.sh" "$root/build"
ctest --test-dir "$root/build" --output-on-failure --parallel "$(nproc)" "$@"
