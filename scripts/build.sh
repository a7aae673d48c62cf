#!/usr/bin/env bash
# Installs dependencies (if missing) and builds lvbrt incrementally.
# Usage: scripts/build.sh [BUILD_DIR] [extra cmake args...]   (default: build/, Release)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${1:-"$root/build"}
shift || true
bash "$root/scripts/install-deps.sh"
generator=()
if command -v ninja >/dev/null 2>&1 && [ ! -f "$build_dir/Makefile" ]; then generator=(-G Ninja); fi
cmake -S "$root" -B "$build_dir" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$build_dir" --parallel "$(nproc)"
