#!/usr/bin/env bash
# The paper's Table 6 on the simulated T&I engine: bunny.aff, kitchen_paper.aff and
# robots_paper.aff, LVB off and on (paper mode), two independent runs side by side on the
# machine's cores; writes the summaries to docs/results/table6.json, which
# scripts/paper-tables.sh turns into the Table 6 section of docs/RESULTS.md.
#
# Usage: scripts/sim-table6.sh [WIDTH HEIGHT]   (default 1920 1080)
# The configuration is configs/tni_table6.toml (the calibrated [open] knobs, docs/sim.md
# "Table 6"); the kd-tree is the `paper` preset (the paper's leaf counts), the bits tight
# (cell bounds cull nothing on these scenes, docs/lvb.md). Scenes come from $LVBRT_SCENES.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck source=scripts/results-common.sh
source "$root/scripts/results-common.sh"
config="$root/configs/tni_table6.toml"
# The table is written beside its target and renamed into place once complete (a failed run
# leaves the last table untouched).
out="$root/docs/results/table6.json"
tmp="$root/docs/results/.table6.json.tmp"
trap 'rm -rf "$work" "$tmp"' EXIT

jobs=()
for scene in stanford-bunny/bunny.aff bart/kitchen/kitchen_paper.aff bart/robots/robots_paper.aff; do
  for lvb in off paper; do
    jobs+=("$scene $lvb")
  done
done
run_one() {
  local scene=$1 lvb=$2
  local name
  name=$(basename "$scene" .aff)
  echo "sim-table6: $name, LVB $lvb" >&2
  local bounds=()
  [ "$lvb" = off ] || bounds=(--lvb-bounds tight)  # refused with --lvb off (it would do nothing)
  "$lvbrt" sim "$scenes/$scene" --config "$config" --kd-preset paper --lvb "$lvb" "${bounds[@]}" \
    --width "$width" --height "$height" -q --json "$work/$name.$lvb.json"
}
export -f run_one
export lvbrt scenes config width height work
printf '%s\n' "${jobs[@]}" | xargs -P "$(nproc)" -L 1 bash -c 'run_one $0 $1'

mkdir -p "$root/docs/results"
python3 - "$work" "$width" "$height" >"$tmp" <<'EOF'
import json, os, sys
work, width, height = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
out = {"width": width, "height": height, "config": "configs/tni_table6.toml", "kd_preset": "paper", "bounds": "tight", "runs": {}}
for f in sorted(os.listdir(work)):
    j = json.load(open(os.path.join(work, f)))
    r = j["result"]
    name, lvb = f[:-len(".json")].rsplit(".", 1)
    units = r["stats"]["units"]
    cycles = r["cycles"]["all"]
    out["runs"].setdefault(name, {})[lvb] = {
        "ms_all": r["ms"]["all"], "ms_shadow": r["ms"]["shadow"],
        "cycles_all": r["cycles"]["all"], "cycles_shadow": r["cycles"]["shadow"],
        "rays": r["rays"], "culled": sum(l["culled"] for l in r["lights"]),
        "tests": sum(l["tests"] for l in r["lights"]),
        "utilization": {k: v["issue_cycles"] / cycles / j["config"][k]["count"] for k, v in units.items()},
        "host_seconds": r["host"]["seconds"],
    }
print(json.dumps(out, indent=1, sort_keys=True))
EOF
mv -f "$tmp" "$out"
echo "sim-table6: wrote docs/results/table6.json" >&2
