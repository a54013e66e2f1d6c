#!/usr/bin/env bash
# Configures and builds seisview in build/ (Release), or in the folder given as $1 with the CMake
# options that follow it. SEISVIEW_TARGETS (space-separated) limits the build to those targets.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$root/build}
shift || true
generator=()
if command -v ninja >/dev/null 2>&1; then
  generator=(-G Ninja)
fi
if [[ ! -f $build/CMakeCache.txt ]]; then
  cmake -S "$root" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release "$@"
else
  cmake -S "$root" -B "$build" "$@" >/dev/null
fi
targets=()
for target in ${SEISVIEW_TARGETS:-}; do
  targets+=(--target "$target")
done
cmake --build "$build" -j2 "${targets[@]}"
