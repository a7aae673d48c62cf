#!/usr/bin/env bash
# The per-triangle visibility classes on the paper's three scenes at the default depth:
# decided share and ceiling (`lvbrt classes --ceiling`) and the shadow pass against Embree
# (`lvbrt bench lvb`); writes docs/results/classes.json and its section of docs/RESULTS.md
# (scripts/results_classes.py; scripts/paper-tables.sh renders the same section when it
# regenerates the file). About 5 minutes on 2 cores at 1920x1080.
# Usage: scripts/classes-table.sh [WIDTH HEIGHT]   (default 1920 1080). Scenes from $LVBRT_SCENES.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck source=scripts/results-common.sh
source "$root/scripts/results-common.sh"
out="$root/docs/results/classes.json"
tmp="$root/docs/results/.classes.json.tmp"
trap 'rm -rf "$work" "$tmp" "$root/docs/RESULTS.md.classes.tmp"' EXIT
for scene in bart/kitchen/kitchen_paper.aff bart/robots/robots_paper.aff stanford-bunny/bunny.aff; do
  name=$(basename "$scene" .aff)
  echo "classes-table: $name" >&2
  "$lvbrt" classes "$scenes/$scene" --width "$width" --height "$height" --ceiling --json -q >"$work/$name.classes.json"
  "$lvbrt" bench lvb "$scenes/$scene" --width "$width" --height "$height" --repeats 3 --json -q >"$work/$name.bench.json"
done
python3 - "$work" "$width" "$height" >"$tmp" <<'PY'
import json, sys, os
work, width, height = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
t = {"width": width, "height": height, "scenes": {}}
for name in ("kitchen_paper", "robots_paper", "bunny"):
    c = json.load(open(os.path.join(work, name + ".classes.json")))
    b = json.load(open(os.path.join(work, name + ".bench.json")))
    c.pop("per_light", None)
    t["scenes"][name] = {"classes": c, "bench": {k: b[k] for k in ("passes", "classes", "shadow_tests", "host", "lvbrt")}}
print(json.dumps(t, indent=1))
PY
mv -f "$tmp" "$out"
# Replace the section in RESULTS.md (from its heading to the next one or the end).
python3 - "$root/docs/RESULTS.md" "$(python3 "$root/scripts/results_classes.py" "$out")" <<'PY'
import sys
path, section = sys.argv[1], sys.argv[2] + "\n"
text = open(path).read()
head = "## Beyond the paper: per-triangle visibility classes"
if head in text:
    start = text.index(head)
    end = text.find("\n## ", start + 1)
    text = text[:start] + section + (text[end + 1:] if end >= 0 else "")
else:
    text = text.rstrip("\n") + "\n\n" + section
open(path + ".classes.tmp", "w").write(text)
PY
mv -f "$root/docs/RESULTS.md.classes.tmp" "$root/docs/RESULTS.md"
echo "classes-table: wrote $out and its section of docs/RESULTS.md" >&2
