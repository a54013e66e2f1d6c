#!/usr/bin/env bash
# Work areas: conversion time against segyio's cube load and the copy floor, and what opening a
# converted work area and drawing its first slices read, all in one run on one machine.
#
#   bench/run_workarea_bench.sh [BUILD_DIR]    (default: build, next to this script's parent)
#
# Builds nothing: BUILD_DIR must hold src/tools/seis and bench/workarea_bench (configure with
# -DSEISVIEW_BUILD_BENCH=ON). Environment:
#   SEISVIEW_BENCH_DIR          where the files are written and kept: the conversion survey and
#                               the slice work area are made once and reused (default: a
#                               temporary directory removed at exit). Outputs of the timed runs
#                               (copies, work areas) go there too and are removed after each run.
#   SEISVIEW_BENCH_SHAPE        INLINESxCROSSLINESxSAMPLES of the synthetic IBM survey that is
#                               converted (400x400x1000, 678 MB)
#   SEISVIEW_BENCH_SLICE_SHAPE  the survey whose work area the slices are read from
#                               (700x700x1000: a 1.96 GB volume); "none" skips that part
#   SEISVIEW_BENCH_RUNS         timed runs of each contender, the best is reported (3)
#   SEISVIEW_BENCH_PYTHON       the python with segyio (default /usr/bin/python3)
# Part 1 times, round by round (each contender once per round, best of the rounds):
#   cp FILE COPY && sync COPY     the copy floor on the same disk; cp copies in the kernel
#                                 (copy_file_range) and sync COPY fsyncs the copy, as seis convert
#                                 fsyncs its volume (and its small files) before it returns
#   dd bs=4M conv=fsync           a copy through user space, also fsynced (for comparison)
#   seis convert FILE WA --force  default threads (one per core), and --threads 1
#   seis convert to /dev/shm      a diagnostic: no disk, no writeback (tmpfs), 2 threads and 1
#   segyio.tools.cube(FILE)       timed inside python (segyio.open + cube into memory), and the
#                                 whole python process (start-up, imports) from outside
# Before each timed command the previous outputs are removed, dirty pages written back (sync)
# and the survey read once (cat), so every contender starts from the same page cache state.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$repo/build}"
seis="$build/src/tools/seis"
bench="$build/bench/workarea_bench"
python="${SEISVIEW_BENCH_PYTHON:-/usr/bin/python3}"
shape="${SEISVIEW_BENCH_SHAPE:-400x400x1000}"
slice_shape="${SEISVIEW_BENCH_SLICE_SHAPE:-700x700x1000}"
runs="${SEISVIEW_BENCH_RUNS:-3}"

for exe in "$seis" "$bench"; do
    if [[ ! -x "$exe" ]]; then
        echo "run_workarea_bench: $exe is missing; build with -DSEISVIEW_BUILD_BENCH=ON first" >&2
        exit 1
    fi
done
if ! "$python" -c 'import segyio, numpy' 2>/dev/null; then
    echo "run_workarea_bench: $python cannot import segyio and numpy" >&2
    exit 1
fi
parse_shape() {
    if [[ ! "$1" =~ ^([0-9]+)x([0-9]+)x([0-9]+)$ ]]; then
        echo "run_workarea_bench: a shape must look like 400x400x1000, not '$1'" >&2
        exit 1
    fi
    shape_args=(--inlines "${BASH_REMATCH[1]}" --crosslines "${BASH_REMATCH[2]}"
        --samples "${BASH_REMATCH[3]}" --format ibm)
}

if [[ -n "${SEISVIEW_BENCH_DIR:-}" ]]; then
    work="$SEISVIEW_BENCH_DIR"
    mkdir -p "$work"
else
    work="$(mktemp -d "${TMPDIR:-/tmp}/seisview_workarea_bench.XXXXXX")"
fi
work="$(cd "$work" && pwd)"
shm=""
if [[ -d /dev/shm && -w /dev/shm ]]; then
    shm="$(mktemp -d /dev/shm/seisview_workarea_bench.XXXXXX)"
fi
cleanup() {
    rm -rf "$work/copy.sgy" "$work/wa"
    if [[ -n "$shm" ]]; then
        rm -rf "$shm"
    fi
    if [[ -z "${SEISVIEW_BENCH_DIR:-}" ]]; then
        rm -rf "$work"
    fi
}
trap cleanup EXIT

have_time=0
if [[ -x /usr/bin/time ]]; then
    have_time=1
fi

echo "== machine"
echo "date:   $(date -u +%Y-%m-%dT%H:%M:%SZ)"
echo "cpu:    $(lscpu | sed -n 's/^Model name:[[:space:]]*//p' | head -1)" \
    "(family $(lscpu | sed -n 's/^CPU family:[[:space:]]*//p' | head -1)," \
    "model $(lscpu | sed -n 's/^Model:[[:space:]]*//p' | head -1))"
echo "cores:  $(nproc)"
echo "memory: $(awk '/MemTotal/ {printf "%.1f GiB", $2 / 1048576}' /proc/meminfo)"
echo "kernel: $(uname -r)"
echo "load:   $(cut -d' ' -f1-3 /proc/loadavg) (1, 5, 15 min; other work on the machine skews timings)"
echo "disk:   $(df -hT "$work" | awk 'NR == 2 {print $1 ", " $2 ", " $5 " free"}')"
echo "segyio: $("$python" -c 'import segyio, numpy; print(segyio.__version__, "numpy", numpy.__version__)')"

parse_shape "$shape"
file="$work/survey_${shape}_ibm.sgy"
if [[ ! -f "$file" ]]; then
    echo "== writing $file"
    "$seis" synth "$file" "${shape_args[@]}"
fi
bytes="$(stat -c %s "$file")"
echo "file:   $file ($bytes bytes)"

# Drops one file's pages from the page cache (posix_fadvise DONTNEED on that file only).
evict() {
    "$python" -c 'import os, sys
fd = os.open(sys.argv[1], os.O_RDONLY)
os.fsync(fd)
os.posix_fadvise(fd, 0, 0, os.POSIX_FADV_DONTNEED)
os.close(fd)' "$1"
}

# A freshly written file sits in the page cache in the small folios its writes made, and mapping
# those costs several times more than mapping what readahead brings in (docs/performance.md, SEG-Y
# reader): drop the survey and read it back, so that it is in the state of a survey opened from
# disk, for every contender alike.
echo "== warming the page cache (drop, then read back through readahead)"
evict "$file"
cat "$file" >/dev/null

results="$work/convert_runs.txt"
: >"$results"
rm -f "$work"/out_*.txt  # outputs of an earlier run (kept in SEISVIEW_BENCH_DIR)
now_ns() { date +%s%N; }
prepare() {
    rm -rf "$work/copy.sgy" "$work/wa"
    if [[ -n "$shm" ]]; then
        rm -rf "${shm:?}/wa"
    fi
    sync
    cat "$file" >/dev/null
}
# timed LABEL ROUND COMMAND...: runs COMMAND (stdout to $work/out_LABEL_ROUND.txt) and appends
# "LABEL ROUND WALL_NS USER_S SYS_S" to the results.
timed() {
    local label="$1" round="$2"
    shift 2
    prepare
    local out="$work/out_${label}_${round}.txt" t0 t1 usage="- -"
    t0="$(now_ns)"
    if ((have_time)); then
        /usr/bin/time -f '%U %S' -o "$work/time.txt" "$@" >"$out"
    else
        "$@" >"$out"
    fi
    t1="$(now_ns)"
    if ((have_time)); then
        usage="$(tail -1 "$work/time.txt")"
    fi
    echo "$label $round $((t1 - t0)) $usage" >>"$results"
    printf '  %-15s round %s: %6d ms (user/sys s: %s)\n' "$label" "$round" \
        $(((t1 - t0) / 1000000)) "$usage"
}

segyio_cube='import json, sys, time
t0 = time.perf_counter()
import segyio
t1 = time.perf_counter()
cube = segyio.tools.cube(sys.argv[1])  # segyio.open (iline 189, xline 193) + every trace
t2 = time.perf_counter()
assert cube.dtype.name == "float32" and cube.ndim == 3
print(json.dumps({"import_seconds": t1 - t0, "cube_seconds": t2 - t1, "shape": cube.shape}))'

echo "== part 1: conversion, $runs rounds"
for round in $(seq 1 "$runs"); do
    # shellcheck disable=SC2016 # $1 and $2 are sh -c's own arguments
    timed cp_sync "$round" sh -c 'cp "$1" "$2" && sync "$2"' sh "$file" "$work/copy.sgy"
    timed dd_fsync "$round" dd if="$file" of="$work/copy.sgy" bs=4M conv=fsync status=none
    timed convert "$round" "$seis" convert "$file" "$work/wa" --force --json
    timed convert_t1 "$round" "$seis" convert "$file" "$work/wa" --force --json --threads 1
    if [[ -n "$shm" ]]; then
        timed convert_shm "$round" "$seis" convert "$file" "$shm/wa" --force --json
        timed convert_shm_t1 "$round" "$seis" convert "$file" "$shm/wa" --force --json --threads 1
    fi
    timed segyio_cube "$round" "$python" -c "$segyio_cube" "$file"
done
volume_bytes="$(stat -c %s "$work/wa/volume.vti" 2>/dev/null || true)"
if [[ -z "$volume_bytes" ]]; then
    "$seis" convert "$file" "$work/wa" --force --json >/dev/null
    volume_bytes="$(stat -c %s "$work/wa/volume.vti")"
fi

# Where convert's time goes on the disk: one more run under strace, timing the calls that wait
# for the volume to reach the disk (strace slows the run itself; only these calls' durations are
# used).
sync_report="$work/convert_strace.txt"
if command -v strace >/dev/null; then
    prepare
    strace -f -T -e trace=msync,fsync,fdatasync,sync_file_range -o "$sync_report" \
        "$seis" convert "$file" "$work/wa" --force --json >/dev/null
else
    : >"$sync_report"
fi
rm -rf "$work/copy.sgy" "$work/wa"

echo "load after part 1: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "== part 1: table"
"$python" - "$bytes" "$volume_bytes" "$results" "$work" "$sync_report" <<'EOF'
import collections
import json
import re
import sys

file_bytes, volume_bytes = int(sys.argv[1]), int(sys.argv[2])
work, sync_report = sys.argv[4], sys.argv[5]
runs = collections.defaultdict(list)
for line in open(sys.argv[3]):
    label, rnd, wall, user, sys_ = line.split()
    runs[label].append({"round": rnd, "wall": int(wall) / 1e9, "user": user, "sys": sys_})


def best(label):
    return min(runs[label], key=lambda r: r["wall"])


def output(label, rnd):
    return json.loads(open(f"{work}/out_{label}_{rnd}.txt").read())


rows = []  # (name, seconds, user, sys)
for label, name in [
        ("cp_sync", "copy floor: cp FILE COPY && sync COPY (same disk)"),
        ("dd_fsync", "dd if=FILE of=COPY bs=4M conv=fsync (same disk)"),
        ("convert", "seis convert FILE WA --force (2 threads), process"),
        ("convert_t1", "seis convert FILE WA --force --threads 1, process"),
        ("convert_shm", "seis convert to /dev/shm (tmpfs: no disk; diagnostic), process"),
        ("convert_shm_t1", "seis convert to /dev/shm --threads 1 (diagnostic), process")]:
    if runs[label]:
        b = best(label)
        rows.append((name, b["wall"], b["user"], b["sys"]))
        if label.startswith("convert"):
            own = min(output(label, r["round"])["seconds"] for r in runs[label])
            rows.append((name.replace(", process", "") + ": its own \"seconds\"", own, "", ""))
cube = min((output("segyio_cube", r["round"])["cube_seconds"], r["round"])
           for r in runs["segyio_cube"])
b = best("segyio_cube")
rows.append(("segyio.tools.cube(FILE), timed inside python (open + cube)", cube[0], "", ""))
rows.append(("segyio.tools.cube(FILE), whole python process (start-up, imports)", b["wall"],
             b["user"], b["sys"]))

print(f"Survey {file_bytes} bytes ({file_bytes / 1e6:.1f} MB); volume {volume_bytes} bytes "
      f"({volume_bytes / 1e6:.1f} MB). MB/s = survey bytes / time (1 MB = 10^6 bytes); best of "
      f"{len(runs['convert'])}; user and sys are of the best run (/usr/bin/time).\n")
print("| Contender | s | MB/s | user s | sys s |\n|---|---:|---:|---:|---:|")
for name, seconds, user, sys_ in rows:
    print(f"| {name} | {seconds:.3f} | {file_bytes / seconds / 1e6:.0f} | {user} | {sys_} |")

convert = best("convert")["wall"]
floor = best("cp_sync")["wall"]
ratios = [
    ("segyio cube (inside python) / convert: target >= 1.5", cube[0] / convert),
    ("segyio cube (whole process) / convert", best("segyio_cube")["wall"] / convert),
    ("convert / copy floor (cp + sync): target <= 2", convert / floor),
    ("convert / dd conv=fsync", convert / best("dd_fsync")["wall"]),
    ("convert --threads 1 / convert (2 threads): the parallel speed-up",
     best("convert_t1")["wall"] / convert),
]
if runs["convert_shm"]:
    ratios.append(("convert to /dev/shm / convert to disk", best("convert_shm")["wall"] / convert))
    ratios.append(("convert to /dev/shm: --threads 1 / 2 threads (speed-up without the disk)",
                   best("convert_shm_t1")["wall"] / best("convert_shm")["wall"]))
print("\n| Ratio | |\n|---|---:|")
for name, value in ratios:
    print(f"| {name} | {value:.2f} |")
print()
print(f"segyio cube target (>= 1.5): {'met' if cube[0] / convert >= 1.5 else 'NOT met'}; "
      f"copy floor target (<= 2): {'met' if convert / floor <= 2 else 'NOT met'}")

calls = collections.defaultdict(list)
for line in open(sync_report):
    m = re.search(r"\b(msync|fsync|fdatasync|sync_file_range)\(.*<([0-9.]+)>", line)
    if m:
        calls[m.group(1)].append(float(m.group(2)))
if calls:
    print("one more convert under strace, calls that wait for the disk: " + "; ".join(
        f"{name}: {len(times)} calls, {sum(times):.3f} s in all, longest {max(times):.3f} s"
        for name, times in sorted(calls.items())))
EOF

if [[ "$slice_shape" == "none" ]]; then
    exit 0
fi

echo "== part 2: slices of a large work area"
slice_wa="$work/slices_${slice_shape}_wa"
if [[ ! -f "$slice_wa/workarea.json" ]]; then
    parse_shape "$slice_shape"
    slice_file="$work/slices_${slice_shape}_ibm.sgy"
    echo "== writing $slice_file and converting it once into $slice_wa"
    "$seis" synth "$slice_file" "${shape_args[@]}"
    evict "$slice_file"
    cat "$slice_file" >/dev/null
    sync
    "$seis" convert "$slice_file" "$slice_wa" --force --json
    rm -f "$slice_file"  # only the work area is needed from here on
fi
echo "volume: $(stat -c %s "$slice_wa/volume.vti") bytes"
echo "-- as the library maps it (MADV_RANDOM)"
"$bench" "$slice_wa"
echo "-- what-if: MADV_SEQUENTIAL on the map just before the first time slice"
"$bench" "$slice_wa" --advise-time-slice sequential
