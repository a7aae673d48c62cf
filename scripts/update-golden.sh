#!/usr/bin/env bash
# Regenerates the renderer's golden images (tests/data/golden/*.png) with a Release build,
# from the same code path and parameters the Golden.* tests compare against.
# Usage: scripts/update-golden.sh [BUILD_DIR]   (default: build/; needs $LVBRT_SCENES or
# ../shared/scenes for kitchen). For every file that changes it first writes
# BUILD_DIR/golden-diff/NAME.diff.png (the absolute difference to the old file, x16) and
# prints the PSNR between old and new: look at those and at the images before committing.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${1:-"$root/build"}
generator=()
if command -v ninja >/dev/null 2>&1 && [ ! -f "$build_dir/Makefile" ]; then generator=(-G Ninja); fi
cmake -S "$root" -B "$build_dir" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build_dir" --target lvbrt_render_tests --parallel "$(nproc)"
# CI=true turns a missing shared scene into a failure instead of a silent skip.
diff_dir="$build_dir/golden-diff"
rm -rf "$diff_dir"
CI=true LVBRT_UPDATE_GOLDEN=1 LVBRT_GOLDEN_OUT="$diff_dir" "$build_dir/tests/lvbrt_render_tests" --gtest_filter='Golden.*'
# Then compare normally, so a broken update shows at once.
"$build_dir/tests/lvbrt_render_tests" --gtest_filter='Golden.*'
ls -l "$root/tests/data/golden"
if [ -d "$diff_dir" ] && ls "$diff_dir"/*.diff.png >/dev/null 2>&1; then
  echo "difference pictures of the changed files (x16):"
  ls -1 "$diff_dir"/*.diff.png
else
  echo "no golden image changed"
fi
