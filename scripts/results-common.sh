# Sourced (after their own option parsing) by the scripts that regenerate docs/RESULTS.md and
# docs/results/: the shared scenes ($LVBRT_SCENES, default ../shared/scenes beside the
# project), the image size from the remaining arguments (default 1920 1080), a built lvbrt,
# and a scratch folder ($work, which the caller's trap removes).
scenes=${LVBRT_SCENES:-"$root/../shared/scenes"}
width=${1:-1920}
height=${2:-1080}
lvbrt="$root/build/bin/lvbrt"
[ -x "$lvbrt" ] || bash "$root/scripts/build.sh" "$root/build"
work=$(mktemp -d)
