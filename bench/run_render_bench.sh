#!/usr/bin/env bash
# The ray caster against VTK's two mappers (issue 4), all the figures of docs/performance.md in
# one run: the 256^3 and 512^3 synthetic surveys at 512^2 and 1024^2, both transfer functions;
# the speed/accuracy sweep at 512^2 with its charts; the inner loop alone.
#
#   bench/run_render_bench.sh [BUILD_DIR] [OUT_DIR]
#
# Builds nothing: BUILD_DIR (default: build) must hold bench/render_bench and bench/ray_run_bench.
# OUT_DIR (default: a new temporary folder) receives the raw output of each step, the images
# and the charts (sweep-typical-512.png, sweep-sparse-512.png). About 15 minutes on 2 cores.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$repo/build}"
out="${2:-$(mktemp -d "${TMPDIR:-/tmp}/seisview_render_bench.XXXXXX")}"
mkdir -p "$out/images-256" "$out/images-512"
for exe in render_bench ray_run_bench; do
    if [[ ! -x "$build/bench/$exe" ]]; then
        echo "run_render_bench: $build/bench/$exe is missing; build it first" >&2
        exit 1
    fi
done

{
    echo "date: $(date -u '+%Y-%m-%d %H:%M UTC')"
    echo "commit: $(git -C "$repo" rev-parse --short HEAD 2>/dev/null || echo unknown)"
    echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2-) ($(nproc) cores)"
    echo "memory: $(free -g | awk '/Mem:/ {print $2}') GiB"
    echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
} | tee "$out/machine.txt"

step() {
    local name=$1
    shift
    echo "== $name: $*" >&2
    "$@" >"$out/$name.txt" 2>&1
    tail -n 40 "$out/$name.txt"
}

step inner-loop "$build/bench/ray_run_bench" --benchmark_repetitions=3 \
    --benchmark_report_aggregates_only=true
# The 256^3 survey: errors against the reference at full size.
step volume-256 "$build/bench/render_bench" --volume 256 --sizes 512,1024 --frames 5 \
    --out "$out/images-256"
# The 512^3 survey: the reference at 256^2 (1/16-voxel steps through 512^3 at full size would
# take an hour), images box-filtered down to it.
step volume-512 "$build/bench/render_bench" --volume 512 --sizes 512,1024 --frames 3 \
    --reference-size 256 --no-variants --out "$out/images-512"
step sweep "$build/bench/render_bench" --volume 256 --sizes 512 --frames 3 --sweep \
    --plot "$out/sweep.png"
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$out/machine.txt"
echo "results in $out"
