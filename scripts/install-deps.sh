#!/usr/bin/env bash
# Installs the Debian 12 packages lvbrt needs to build, test, benchmark and fuzz.
# Idempotent: does nothing (and exits 0) when every package is already present;
# runs `apt-get update` only when something is missing.
set -euo pipefail

packages=(
  # toolchain and build
  g++ cmake make ninja-build pkg-config
  # libraries (see README "Dependencies")
  libtbb-dev libcli11-dev nlohmann-json3-dev libtomlplusplus-dev libstb-dev
  libtinyobjloader-dev libembree-dev libopenexr-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # the tests' exact ray reference (rational arithmetic)
  libgmp-dev
  # fuzzing (libFuzzer ships with clang's runtime)
  clang libclang-rt-14-dev
  # scripts/paper-tables.sh formats its tables with Python
  python3
)

missing=()
for pkg in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  sudo_cmd=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
