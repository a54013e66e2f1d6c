#!/usr/bin/env bash
# SEG-Y reader throughput against its floors and against segyio, all on one file in one run.
#
#   bench/run_segy_bench.sh [BUILD_DIR]        (default: build, next to this script's parent)
#
# Builds nothing: BUILD_DIR must hold src/tools/seis and bench/segy_bench (configure with
# -DSEISVIEW_BUILD_BENCH=ON). Environment:
#   SEISVIEW_BENCH_SEGY    an existing SEG-Y file to use instead of a synthetic one
#   SEISVIEW_BENCH_SHAPE   INLINESxCROSSLINESxSAMPLES of the synthetic IBM file (400x400x1000,
#                          about 680 MB; e.g. 100x100x500 for a quick try)
#   SEISVIEW_BENCH_DIR     where the synthetic file is written and kept (default: a temporary
#                          directory removed at exit)
#   SEISVIEW_BENCH_PYTHON  the python with segyio (default /usr/bin/python3)
# Prints the machine, the date, the raw results and a markdown table of GB/s (file bytes / time,
# 1 GB = 1e9 bytes, best of 3 for everything).
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$repo/build}"
seis="$build/src/tools/seis"
bench="$build/bench/segy_bench"
python="${SEISVIEW_BENCH_PYTHON:-/usr/bin/python3}"
shape="${SEISVIEW_BENCH_SHAPE:-400x400x1000}"

for exe in "$seis" "$bench"; do
    if [[ ! -x "$exe" ]]; then
        echo "run_segy_bench: $exe is missing; build with -DSEISVIEW_BUILD_BENCH=ON first" >&2
        exit 1
    fi
done
if ! "$python" -c 'import segyio, numpy' 2>/dev/null; then
    echo "run_segy_bench: $python cannot import segyio and numpy" >&2
    exit 1
fi

if [[ -n "${SEISVIEW_BENCH_DIR:-}" ]]; then
    work="$SEISVIEW_BENCH_DIR"
    mkdir -p "$work"
else
    work="$(mktemp -d "${TMPDIR:-/tmp}/seisview_segy_bench.XXXXXX")"
    trap 'rm -rf "$work"' EXIT
fi

if [[ -n "${SEISVIEW_BENCH_SEGY:-}" ]]; then
    file="$SEISVIEW_BENCH_SEGY"
else
    if [[ ! "$shape" =~ ^([0-9]+)x([0-9]+)x([0-9]+)$ ]]; then
        echo "run_segy_bench: SEISVIEW_BENCH_SHAPE must look like 400x400x1000" >&2
        exit 1
    fi
    file="$work/survey_${shape}_ibm.sgy"
    if [[ ! -f "$file" ]]; then
        echo "== writing $file"
        "$seis" synth "$file" --inlines "${BASH_REMATCH[1]}" --crosslines "${BASH_REMATCH[2]}" \
            --samples "${BASH_REMATCH[3]}" --format ibm
    fi
fi
bytes="$(stat -c %s "$file")"

echo "== machine"
echo "date:   $(date -u +%Y-%m-%dT%H:%M:%SZ)"
echo "cpu:    $(lscpu | sed -n 's/^Model name:[[:space:]]*//p' | head -1)" \
    "(family $(lscpu | sed -n 's/^CPU family:[[:space:]]*//p' | head -1)," \
    "model $(lscpu | sed -n 's/^Model:[[:space:]]*//p' | head -1))"
echo "cores:  $(nproc)"
echo "memory: $(awk '/MemTotal/ {printf "%.1f GiB", $2 / 1048576}' /proc/meminfo)"
echo "kernel: $(uname -r)"
"$seis" scan "$file" | head -20 || true
echo "file:   $file ($bytes bytes)"

# Drops this file's pages from the page cache (posix_fadvise DONTNEED on this file only).
evict() {
    "$python" -c 'import os, sys
fd = os.open(sys.argv[1], os.O_RDONLY)
os.fsync(fd)
os.posix_fadvise(fd, 0, 0, os.POSIX_FADV_DONTNEED)
os.close(fd)' "$file"
    if command -v fincore >/dev/null; then
        fincore --noheadings --output RES "$file" | sed 's/^/    resident after eviction: /'
    fi
}

# A file that was just written (by seis synth, cp, a download) sits in the page cache in the
# small folios its writes made, and mapping those costs several times more than mapping the large
# folios that readahead makes when a file is read from disk, as any survey a user opens is. So
# the file is dropped and read back first: every run then measures the same, usual, state.
echo "== warming the page cache (drop, then read back through readahead)"
evict
cat "$file" >/dev/null
cat "$file" >/dev/null

now_ns() { date +%s%N; }
best_cat_ns=""
for _ in 1 2 3; do
    t0="$(now_ns)"
    cat "$file" >/dev/null
    t1="$(now_ns)"
    dt=$((t1 - t0))
    if [[ -z "$best_cat_ns" || "$dt" -lt "$best_cat_ns" ]]; then
        best_cat_ns="$dt"
    fi
done
echo "cat FILE > /dev/null: best of 3 = $((best_cat_ns / 1000000)) ms"

echo "== segy_bench"
SEISVIEW_BENCH_SEGY="$file" "$bench" --benchmark_out="$work/segy_bench.json" \
    --benchmark_out_format=json --benchmark_report_aggregates_only=false

echo "== segyio ($("$python" -c 'import segyio; print(segyio.__version__)'))"
"$python" - "$file" "$work/segyio.json" <<'EOF'
import json
import sys
import time

import segyio

path, out = sys.argv[1], sys.argv[2]


def best_of(n, fn):
    best = None
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        dt = time.perf_counter() - t0
        best = dt if best is None else min(best, dt)
    return best


def open_geometry():
    with segyio.open(path) as f:  # iline 189, xline 193: infers the cube
        assert f.unstructured is False


def all_keys():
    # every trace header's inline and crossline: what a full header scan reads
    with segyio.open(path, ignore_geometry=True) as f:
        f.attributes(segyio.TraceField.INLINE_3D)[:]
        f.attributes(segyio.TraceField.CROSSLINE_3D)[:]


def raw(mmap):
    def run():
        with segyio.open(path) as f:
            if mmap:
                f.mmap()
            data = f.trace.raw[:]  # every trace decoded to float32
            assert data.dtype.name == "float32"
    return run


results = {
    "segyio_open": best_of(3, open_geometry),
    "segyio_attributes": best_of(3, all_keys),
    "segyio_raw": best_of(3, raw(False)),
    "segyio_raw_mmap": best_of(3, raw(True)),
}
for name, seconds in results.items():
    print(f"{name}: best of 3 = {seconds * 1e3:.1f} ms")
with open(out, "w") as f:
    json.dump(results, f)
EOF

# Cold: the file is dropped before each single pass.
echo "== cold page cache, one pass each"
evict
t0="$(now_ns)"
cat "$file" >/dev/null
t1="$(now_ns)"
cold_cat_ns=$((t1 - t0))
echo "cat cold: $((cold_cat_ns / 1000000)) ms"
evict
SEISVIEW_BENCH_SEGY="$file" "$bench" --benchmark_filter='^BM_DecodeIbm/keep_map:0' \
    --benchmark_out="$work/segy_bench_cold.json" --benchmark_out_format=json \
    --benchmark_report_aggregates_only=false >/dev/null
evict
"$python" - "$file" "$work/segyio_cold.json" <<'EOF2'
import json
import sys
import time

import segyio

t0 = time.perf_counter()
with segyio.open(sys.argv[1]) as f:
    f.trace.raw[:]
seconds = time.perf_counter() - t0
print(f"segyio open + trace.raw[:] cold: {seconds * 1e3:.1f} ms")
json.dump({"segyio_raw": seconds}, open(sys.argv[2], "w"))
EOF2

echo "== table"
"$python" - "$bytes" "$best_cat_ns" "$work/segy_bench.json" "$work/segyio.json" "$cold_cat_ns" \
    "$work/segy_bench_cold.json" "$work/segyio_cold.json" <<'EOF'
import json
import sys

file_bytes = int(sys.argv[1])
cat_seconds = int(sys.argv[2]) / 1e9
bench = json.load(open(sys.argv[3]))
segyio = json.load(open(sys.argv[4]))
cold_cat_seconds = int(sys.argv[5]) / 1e9
cold_bench = json.load(open(sys.argv[6]))
cold_segyio = json.load(open(sys.argv[7]))


def best(prefix):
    """Best repetition's bytes/s of the google-benchmark run whose name starts with prefix."""
    rates = [b["bytes_per_second"] for b in bench["benchmarks"]
             if b["run_type"] == "iteration" and b["run_name"].startswith(prefix)]
    if not rates:
        sys.exit(f"no benchmark {prefix} in the results")
    return max(rates) / 1e9


rows = [
    ("cat FILE > /dev/null (read(2) from the page cache)", file_bytes / cat_seconds / 1e9),
    ("memcpy, trace samples from a fresh map (BM_Memcpy/keep_map:0)", best("BM_Memcpy/keep_map:0")),
    ("memcpy, trace samples from a mapped map (BM_Memcpy/keep_map:1)", best("BM_Memcpy/keep_map:1")),
    ("seisview scan: SegyFile + inferGeometry (BM_Scan)", best("BM_Scan")),
    ("seisview decode, fresh map (BM_DecodeIbm/keep_map:0)", best("BM_DecodeIbm/keep_map:0")),
    ("seisview decode, mapped map (BM_DecodeIbm/keep_map:1)", best("BM_DecodeIbm/keep_map:1")),
    ("pread, 256 traces at a time, no decode (BM_Pread)", best("BM_Pread/")),
    ("what-if: pread + decodeSamples (BM_DecodeIbmPread)", best("BM_DecodeIbmPread")),
    ("segyio.open (geometry)", file_bytes / segyio["segyio_open"] / 1e9),
    ("segyio attributes(189)[:] + attributes(193)[:]", file_bytes / segyio["segyio_attributes"] / 1e9),
    ("segyio trace.raw[:] (fread)", file_bytes / segyio["segyio_raw"] / 1e9),
    ("segyio trace.raw[:] after f.mmap()", file_bytes / segyio["segyio_raw_mmap"] / 1e9),
]
in_cache = [
    ("decodeSamples, 8 MiB of IBM words (BM_DecodeIbmInCache/8388608)",
     best("BM_DecodeIbmInCache/8388608")),
    ("memcpy, 8 MiB (BM_MemcpyInCache/8388608)", best("BM_MemcpyInCache/8388608")),
    ("decodeSamples, 64 KiB of IBM words (BM_DecodeIbmInCache/65536)",
     best("BM_DecodeIbmInCache/65536")),
    ("memcpy, 64 KiB (BM_MemcpyInCache/65536)", best("BM_MemcpyInCache/65536")),
]
value = dict(rows + in_cache)
r = lambda a, b: value[a] / value[b]
name = {key: row[0] for key, row in zip(
    ["cat", "memcpy0", "memcpy1", "scan", "dec0", "dec1", "pread", "decpread", "sopen", "sattr",
     "sraw", "srawmmap"], rows)}
ratios = [
    ("seisview scan / segyio.open", r(name["scan"], name["sopen"])),
    ("seisview scan / segyio attributes (both read every header)", r(name["scan"], name["sattr"])),
    ("seisview decode (fresh map) / segyio trace.raw (fread)", r(name["dec0"], name["sraw"])),
    ("seisview decode (fresh map) / segyio trace.raw (mmap)", r(name["dec0"], name["srawmmap"])),
    ("seisview decode (fresh map) / memcpy (fresh map)", r(name["dec0"], name["memcpy0"])),
    ("seisview decode (mapped) / memcpy (mapped)", r(name["dec1"], name["memcpy1"])),
    ("seisview decode (fresh map) / cat", r(name["dec0"], name["cat"])),
    ("memcpy (fresh map) / pread", r(name["memcpy0"], name["pread"])),
    ("what-if pread + decode / seisview decode (fresh map)", r(name["decpread"], name["dec0"])),
    ("decodeSamples / memcpy, 8 MiB in memory", r(in_cache[0][0], in_cache[1][0])),
    ("decodeSamples / memcpy, 64 KiB in memory", r(in_cache[2][0], in_cache[3][0])),
]
print(f"File: {file_bytes} bytes ({file_bytes / 1e6:.1f} MB), "
      f"{bench['context'].get('segy_traces')} traces x {bench['context'].get('segy_samples')} "
      f"samples, {bench['context'].get('segy_format')}; page cache warm; best of 3.\n")
print("| Whole file (file bytes / time) | GB/s |\n|---|---:|")
for name, v in rows:
    print(f"| {name} | {v:.2f} |")
print("\n| In memory (buffer bytes / time) | GB/s |\n|---|---:|")
for name, v in in_cache:
    print(f"| {name} | {v:.2f} |")
print("\n| Ratio | |\n|---|---:|")
for label, v in ratios:
    print(f"| {label} | {v:.2f} |")

# The first repetition ran on the evicted file; the later ones found it cached again.
cold_decode = [b["bytes_per_second"] for b in cold_bench["benchmarks"]
               if b["run_type"] == "iteration" and b.get("repetition_index", 0) == 0]
cold = [
    ("cat FILE > /dev/null", file_bytes / cold_cat_seconds / 1e9),
    ("seisview decode, fresh map (BM_DecodeIbm/keep_map:0, first repetition)",
     cold_decode[0] / 1e9),
    ("segyio open + trace.raw[:] (fread)", file_bytes / cold_segyio["segyio_raw"] / 1e9),
]
print("\n| Cold page cache, one pass (file bytes / time) | GB/s |\n|---|---:|")
for label, v in cold:
    print(f"| {label} | {v:.2f} |")
EOF
