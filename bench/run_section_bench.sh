#!/usr/bin/env bash
# seisview's section sampler against vtkImageReslice (issue 14): an inline, a crossline, a time
# slice, an oblique plane and a random line from a 256^3 float volume in memory and from a
# memory-mapped work area of the same size, all in one run on one machine.
#
#   bench/run_section_bench.sh [BUILD_DIR]    (default: build, next to this script's parent)
#
# Builds nothing: BUILD_DIR must hold bench/section_bench (configure with -DSEISVIEW_WITH_VTK=ON
# -DSEISVIEW_BUILD_BENCH=ON) and, for the work area, src/tools/seis. Environment:
#   SEISVIEW_BENCH_REPS     repetitions of each benchmark, interleaved at random; the table
#                           gives their medians (12)
#   SEISVIEW_BENCH_SIZE     samples on each axis of the in-memory cube (256)
#   SEISVIEW_BENCH_SEIS     the seis to make the work area with (BUILD_DIR/src/tools/seis)
#   SEISVIEW_BENCH_WORKAREA an existing work area to take the mapped sections from, or "none"
#                           to skip them (default: seis synth + seis convert a 256^3 survey into
#                           a temporary folder, removed at exit)
#   SEISVIEW_BENCH_DIR      where the JSON results go (default: that temporary folder)
# Prints the machine, the raw results and markdown tables of the medians (microseconds a section,
# nanoseconds a sample) and the ratios seisview / VTK (time: below 1 = seisview faster).
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$repo/build}"
bench="$build/bench/section_bench"
seis="${SEISVIEW_BENCH_SEIS:-$build/src/tools/seis}"
reps="${SEISVIEW_BENCH_REPS:-12}"
size="${SEISVIEW_BENCH_SIZE:-256}"

if [[ ! -x "$bench" ]]; then
    echo "run_section_bench: $bench is missing; build with -DSEISVIEW_WITH_VTK=ON" \
        "-DSEISVIEW_BUILD_BENCH=ON first" >&2
    exit 1
fi

tmp="$(mktemp -d "${TMPDIR:-/tmp}/seisview_section_bench.XXXXXX")"
trap 'rm -rf "$tmp"' EXIT
out="${SEISVIEW_BENCH_DIR:-$tmp}"
mkdir -p "$out"

echo "== machine"
echo "date:   $(date -u +%Y-%m-%dT%H:%M:%SZ)"
echo "commit: $(git -C "$repo" rev-parse --short HEAD 2>/dev/null || echo unknown)" \
    "$(git -C "$repo" diff --quiet HEAD -- src/volume bench 2>/dev/null || echo '(with local changes)')"
echo "cpu:    $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')" \
    "(family $(grep -m1 'cpu family' /proc/cpuinfo | cut -d: -f2 | tr -d ' ')," \
    "model $(grep -m1 '^model[[:space:]]*:' /proc/cpuinfo | cut -d: -f2 | tr -d ' '))"
echo "cores:  $(nproc)"
echo "memory: $(awk '/MemTotal/ {printf "%.1f GiB", $2 / 1048576}' /proc/meminfo)"
echo "kernel: $(uname -r)"
echo "load:   $(cut -d' ' -f1-3 /proc/loadavg) (1, 5, 15 min; other work on the machine skews timings)"

workarea="${SEISVIEW_BENCH_WORKAREA:-}"
if [[ -z "$workarea" ]]; then
    if [[ -x "$seis" ]]; then
        echo "== a ${size}^3 work area: seis synth + seis convert in $tmp"
        "$seis" synth "$tmp/survey.sgy" --inlines "$size" --crosslines "$size" \
            --samples "$size" >/dev/null
        "$seis" convert "$tmp/survey.sgy" "$tmp/wa" --force >/dev/null
        rm -f "$tmp/survey.sgy"
        workarea="$tmp/wa"
        # A file just written sits in the page cache in the small folios of its writes, and
        # mapping those is slower than mapping what readahead brings in (docs/performance.md,
        # SEG-Y reader): drop the volume and read it back, as a work area opened from disk.
        python3 -c 'import os, sys
fd = os.open(sys.argv[1], os.O_RDONLY)
os.fsync(fd)
os.posix_fadvise(fd, 0, 0, os.POSIX_FADV_DONTNEED)
os.close(fd)' "$workarea/volume.vti" 2>/dev/null || true
        cat "$workarea/volume.vti" >/dev/null
    else
        echo "== no seis at $seis: the mapped work area is skipped"
        workarea="none"
    fi
fi
if [[ "$workarea" == "none" ]]; then
    unset SEISVIEW_BENCH_WORKAREA
else
    export SEISVIEW_BENCH_WORKAREA="$workarea"
fi

# The repetitions of all the benchmarks are run in a random order, so that a noisy spell on this
# shared machine falls on every contender alike rather than on one contender's repetitions.
echo "== section_bench, $reps repetitions, interleaved"
SEISVIEW_BENCH_SIZE="$size" "$bench" --benchmark_repetitions="$reps" \
    --benchmark_enable_random_interleaving=true \
    --benchmark_min_time=0.2 --benchmark_report_aggregates_only=true \
    --benchmark_out="$out/section_bench.json" --benchmark_out_format=json
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"

echo "== table (medians of $reps repetitions, real time)"
python3 - "$out/section_bench.json" <<'EOF'
import json
import sys

doc = json.load(open(sys.argv[1]))
median = {}
samples = {}
for b in doc["benchmarks"]:
    # the median of the repetitions (a single repetition's own figures when there is one)
    if b.get("aggregate_name") == "median" or (
            b["run_type"] == "iteration" and b["run_name"] not in median):
        median[b["run_name"]] = b["real_time"]  # microseconds (the benchmarks' unit)
        samples[b["run_name"]] = b["samples"]
ctx = doc["context"]
print(f"VTK {ctx.get('vtk_version')}, vtkImageReslice defaults: EnableSMP "
      f"{ctx.get('vtk_enable_smp')}, NumberOfThreads {ctx.get('vtk_threads')}; "
      f"{ctx.get('num_cpus')} CPUs. Volume: {ctx.get('volume')}"
      + (f"; mapped: {ctx['mapped_volume']}" if "mapped_volume" in ctx else "") + ".\n")
peers = [("vtk_nearest_1t", "VTK nearest, 1 thread"),
         ("vtk_linear_1t", "VTK linear, 1 thread"),
         ("vtk_linear_dflt", "VTK linear, default threads")]
cases = ["inline", "crossline", "time_slice", "oblique", "random_line"]
for prefix, title in [("", "in memory"), ("mapped/", "memory-mapped work area")]:
    if f"{prefix}seisview/inline" not in median:
        continue
    print(f"| {title} | samples | seisview us | " + " | ".join(f"{p[1]} us" for p in peers)
          + " | seisview ns/sample | " + " | ".join(f"seisview / {p[1]}" for p in peers) + " |")
    print("|---|---:|" + "---:|" * (2 * len(peers) + 2))
    for case in cases:
        ours = median.get(f"{prefix}seisview/{case}")
        if ours is None:
            continue
        n = samples[f"{prefix}seisview/{case}"]
        times = [median.get(f"{prefix}{p[0]}/{case}") for p in peers]
        cells = [f"{t:.0f}" if t is not None else "" for t in times]
        ratios = [f"{ours / t:.2f}" if t is not None else "" for t in times]
        print(f"| {case} | {n:.0f} | {ours:.0f} | " + " | ".join(cells)
              + f" | {ours * 1e3 / n:.1f} | " + " | ".join(ratios) + " |")
    print()
EOF
