#!/usr/bin/env bash
# seis krige against R gstat (krige() and idw()) on the same synthetic boreholes, the same grid
# nodes and the same model, in one run: whole-process times, nodes per second and the largest
# node-by-node difference; optionally (--full) the full seed grid with seisview alone.
#
#   bench/run_krige_bench.sh [BUILD_DIR] [--full]
#
# Builds nothing: BUILD_DIR (default: build) must hold src/tools/seis and bench/krige_boreholes.
# Needs Rscript with gstat and sp, python3 with numpy, and /usr/bin/time. Environment:
#   SEISVIEW_BENCH_DIR      where the samples and outputs are written and kept (default: a
#                           temporary folder removed at exit)
#   SEISVIEW_BENCH_REPEATS  rounds of the small-grid comparison (default 3; each contender's best
#                           round is reported)
#   SEISVIEW_BENCH_GRID     the small grid, NX,NY,NZ (default 115,100,34: a thousandth of the seed's)
#   SEISVIEW_BENCH_FULL_GRID  the full grid (default 1146,1000,340: 390 M nodes, about 3 GB per
#                           array)
#   SEISVIEW_BENCH_FULL_DIR where the full grid's work area goes (default /tmp; removed after)
#   SEISVIEW_BENCH_PYTHON   the python with numpy (default /usr/bin/python3)
#
# The case: 500 boreholes at fixed-seed random positions over 11500 x 10000 m, sampled every 2 m
# down 340 m (85,000 samples; bench/krige_boreholes.cpp). The grid spans the samples' bounding box
# (seis krige's default bounds); gstat gets the very nodes seis krige reports. Model: ordinary
# kriging with 0.0002 Nug + 0.0045 Sph(3000), anis = c(0, 0, 0, 1, 0.02) (vertical range 60 m),
# the 24 nearest samples (plain distance, gstat's nmax = 24); IDW with power 2, 24 nearest.
# gstat runs as its users run it: one R process, single-threaded (R's reference BLAS); seis krige
# on every core (its default) and with --threads 1. Each contender is timed as a whole process
# (date around the command, /usr/bin/time -v for CPU and peak memory); gstat's krige()/idw() call
# alone is also timed inside R.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$repo/build"
full=0
for arg in "$@"; do
    case "$arg" in
        --full) full=1 ;;
        -h | --help)
            sed -n '2,28p' "${BASH_SOURCE[0]}"
            exit 0
            ;;
        *) build="$arg" ;;
    esac
done
seis="$build/src/tools/seis"
generator="$build/bench/krige_boreholes"
python="${SEISVIEW_BENCH_PYTHON:-/usr/bin/python3}"
repeats="${SEISVIEW_BENCH_REPEATS:-3}"
small_grid="${SEISVIEW_BENCH_GRID:-115,100,34}"
full_grid="${SEISVIEW_BENCH_FULL_GRID:-1146,1000,340}"
full_dir="${SEISVIEW_BENCH_FULL_DIR:-/tmp}"

# The model, near gstat-style weighted least squares (seis krige --fit) on these samples: a
# spherical sill of 0.0045 against the samples' variance 0.0051, reached at 3000 m across and 60 m
# down; the nugget is twice the generator's white-noise variance (0.0001).
nugget=0.0002
psill=0.0045
range=3000
ratio=0.02
nmax=24
model="$nugget Nug(0) + $psill Sph($range)"

for exe in "$seis" "$generator"; do
    if [[ ! -x "$exe" ]]; then
        echo "run_krige_bench: $exe is missing; build the seis and krige_boreholes targets first" >&2
        exit 1
    fi
done
if [[ ! -x /usr/bin/time ]]; then
    echo "run_krige_bench: /usr/bin/time is missing (apt-get install time)" >&2
    exit 1
fi
if ! Rscript -e 'suppressMessages({library(sp); library(gstat)})' >/dev/null 2>&1; then
    echo "run_krige_bench: Rscript cannot load gstat and sp" >&2
    exit 1
fi
if ! "$python" -c 'import numpy' 2>/dev/null; then
    echo "run_krige_bench: $python cannot import numpy" >&2
    exit 1
fi

if [[ -n "${SEISVIEW_BENCH_DIR:-}" ]]; then
    work="$SEISVIEW_BENCH_DIR"
    mkdir -p "$work"
else
    work="$(mktemp -d "${TMPDIR:-/tmp}/seisview_krige_bench.XXXXXX")"
    trap 'rm -rf "$work"' EXIT
fi
mkdir -p "$work/runs"
rm -f "$work/runs/"*

echo "== machine"
echo "date:   $(date -u +%Y-%m-%dT%H:%M:%SZ)"
echo "commit: $(git -C "$repo" rev-parse --short HEAD 2>/dev/null || echo unknown)"
echo "cpu:    $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')" \
    "(family $(grep -m1 'cpu family' /proc/cpuinfo | cut -d: -f2 | tr -d ' ')," \
    "model $(grep -m1 '^model[[:space:]]*:' /proc/cpuinfo | cut -d: -f2 | tr -d ' '))"
echo "cores:  $(nproc)"
echo "memory: $(awk '/MemTotal/ {printf "%.1f GiB", $2 / 1048576}' /proc/meminfo)"
echo "kernel: $(uname -r)"
echo "R:      $(Rscript -e 'cat(R.version.string, "gstat", format(packageVersion("gstat")), "\n")')"
echo "load:   $(cut -d' ' -f1-3 /proc/loadavg)"

samples="$work/boreholes.csv"
echo "== samples"
"$generator" "$samples"
echo "$samples: $(stat -c %s "$samples") bytes"

# Runs a command as a timed whole process: RUN's wall time (date, ns) and /usr/bin/time -v's
# report go to runs/RUN.time, its stdout to runs/RUN.out.
timed() {
    local run=$1
    shift
    local t0 t1
    t0="$(date +%s%N)"
    /usr/bin/time -v -o "$work/runs/$run.time" "$@" >"$work/runs/$run.out" 2>"$work/runs/$run.err" || {
        echo "run_krige_bench: $run failed:" >&2
        cat "$work/runs/$run.err" >&2
        exit 1
    }
    t1="$(date +%s%N)"
    echo "wall_ns: $((t1 - t0))" >>"$work/runs/$run.time"
    echo "  $run: $(((t1 - t0) / 1000000)) ms"
}

# The commands, as arrays (a WORKAREA and the GRID follow): /usr/bin/time runs programs only.
ok_options=(--model "$model" --anisotropy "0,0,0,1,$ratio" --neighbours "$nmax" --json --force)
idw_options=(--method idw --power 2 --neighbours "$nmax" --json --force)
ours() {  # ok|idw WORKAREA GRID [more seis krige options]: prints the command line, one a line
    local method=$1 wa=$2 grid=$3
    shift 3
    local -n options="${method}_options"
    printf '%s\n' "$seis" krige "$samples" "$wa" --grid "$grid" "${options[@]}" "$@"
}

echo "== the grid ($small_grid) and its nodes"
mapfile -t command < <(ours ok "$work/ok.wa" "$small_grid")
"${command[@]}" >"$work/grid.json"
read -r counts firsts steps < <("$python" - "$work/grid.json" <<'EOF'
import json, sys
g = json.load(open(sys.argv[1]))["grid"]
print(",".join(str(c) for c in g["count"]), ",".join(repr(v) for v in g["first"]),
      ",".join(repr(v) for v in g["step"]))
EOF
)
echo "counts $counts, first node $firsts, steps $steps"

gstat() {  # ok|idw OUT_PREFIX: prints the command line, one a line
    printf '%s\n' Rscript "$repo/bench/krige_gstat.R" "$1" "$samples" "$counts" "$firsts" "$steps" \
        "$nmax" "$2" "$nugget" "$psill" "$range" "$ratio"
}
# Times the command that the rest of the line prints: timed_cmd RUN FUNCTION ARGS...
timed_cmd() {
    local run=$1
    shift
    mapfile -t command < <("$@")
    timed "$run" "${command[@]}"
}

echo "== $repeats rounds: each contender once a round"
for round in $(seq 1 "$repeats"); do
    echo "round $round (load $(cut -d' ' -f1 /proc/loadavg))"
    timed_cmd "ours_ok_t0.r$round" ours ok "$work/ok.wa" "$small_grid"
    timed_cmd "ours_ok_t1.r$round" ours ok "$work/ok1.wa" "$small_grid" --threads 1
    timed_cmd "gstat_ok.r$round" gstat ok "$work/gstat_ok"
    timed_cmd "ours_idw_t0.r$round" ours idw "$work/idw.wa" "$small_grid"
    timed_cmd "ours_idw_t1.r$round" ours idw "$work/idw1.wa" "$small_grid" --threads 1
    timed_cmd "gstat_idw.r$round" gstat idw "$work/gstat_idw"
done

echo "== node-by-node comparison"
"$python" "$repo/bench/krige_compare.py" "$work/ok.wa" "$work/gstat_ok" ok >"$work/compare_ok.json"
"$python" "$repo/bench/krige_compare.py" "$work/ok1.wa" "$work/gstat_ok" ok_t1 \
    >"$work/compare_ok_t1.json"
"$python" "$repo/bench/krige_compare.py" "$work/idw.wa" "$work/gstat_idw" idw \
    >"$work/compare_idw.json"
cat "$work/compare_ok.json" "$work/compare_ok_t1.json" "$work/compare_idw.json"

if [[ "$full" == 1 ]]; then
    echo "== the full grid ($full_grid), seis krige alone (load $(cut -d' ' -f1 /proc/loadavg))"
    full_wa="$full_dir/seisview_krige_full.wa"
    timed_cmd full_ok ours ok "$full_wa" "$full_grid"
    du -sb "$full_wa" | cut -f1 >"$work/runs/full_ok.bytes"
    df -h "$full_dir" | tail -1
    rm -rf "$full_wa"
fi
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"

echo "== results"
"$python" - "$work" "$repeats" "$full" <<'EOF'
import glob
import json
import os
import re
import sys

work, repeats, full = sys.argv[1], int(sys.argv[2]), sys.argv[3] == "1"
runs = os.path.join(work, "runs")


def parse(run):
    text = open(os.path.join(runs, run + ".time")).read()
    value = lambda key: re.search(re.escape(key) + r":\s*(\S+)", text).group(1)
    out = open(os.path.join(runs, run + ".out")).read()
    r = {"wall": int(value("wall_ns")) / 1e9, "user": float(value("User time (seconds)")),
         "sys": float(value("System time (seconds)")),
         "rss_mib": int(value("Maximum resident set size (kbytes)")) / 1024}
    if out.lstrip().startswith("{"):
        r["json"] = json.loads(out)
    m = re.search(r"call_seconds=(\S+) load_seconds=(\S+) read_seconds=(\S+) grid_seconds=(\S+)",
                  out)
    if m:
        r["call"], r["load"], r["read"], r["grid"] = map(float, m.groups())
    return r


def best(name):
    rounds = [parse(f"{name}.r{k}") for k in range(1, repeats + 1)]
    return min(rounds, key=lambda r: r["wall"]), rounds


nodes = json.load(open(os.path.join(work, "grid.json")))["nodes"]
rows, ratios = [], []
result = {}
for name, label in [
    ("ours_ok_t0", "seis krige, ordinary (all cores), whole process"),
    ("ours_ok_t1", "seis krige, ordinary, --threads 1, whole process"),
    ("gstat_ok", "gstat krige(), whole Rscript process"),
    ("ours_idw_t0", "seis krige --method idw (all cores), whole process"),
    ("ours_idw_t1", "seis krige --method idw --threads 1, whole process"),
    ("gstat_idw", "gstat idw(), whole Rscript process"),
]:
    b, rounds = best(name)
    result[name] = b
    walls = ", ".join(f"{r['wall']:.2f}" for r in rounds)
    rows.append((label, b["wall"], nodes / b["wall"], b["user"], b["sys"], b["rss_mib"], walls))
    if "json" in b:
        own = min(r["json"]["seconds"] for r in rounds)
        rows.append((label.replace("whole process", "its own \"seconds\""), own, nodes / own,
                     None, None, None, ""))
    if "call" in b:
        call = min(r["call"] for r in rounds)
        rows.append((label.split(",")[0].replace(", whole Rscript process", "") +
                     " call alone (system.time inside R)", call, nodes / call, None, None, None,
                     ", ".join(f"{r['call']:.2f}" for r in rounds)))
        result[name]["best_call"] = call

print(f"nodes: {nodes}; best of {repeats} rounds (all rounds' wall seconds in the last column)\n")
print("| Contender | s | nodes/s | user s | sys s | peak RSS MiB | rounds, s |")
print("|---|---:|---:|---:|---:|---:|---|")
for label, s, rate, user, sys_, rss, walls in rows:
    f = lambda v, fmt: "" if v is None else format(v, fmt)
    print(f"| {label} | {s:.3f} | {rate:,.0f} | {f(user, '.2f')} | {f(sys_, '.2f')} | "
          f"{f(rss, '.0f')} | {walls} |")

w = lambda name: result[name]["wall"]
print("\n| Ratio (speed, whole processes unless said) | |\n|---|---:|")
for label, v in [
    ("seis krige ordinary (all cores) / gstat krige(): target >= 5", w("gstat_ok") / w("ours_ok_t0")),
    ("seis krige ordinary --threads 1 / gstat krige()", w("gstat_ok") / w("ours_ok_t1")),
    ("seis krige ordinary (all cores) / gstat krige() call alone",
     result["gstat_ok"]["best_call"] / w("ours_ok_t0")),
    ("seis krige idw (all cores) / gstat idw()", w("gstat_idw") / w("ours_idw_t0")),
    ("seis krige idw --threads 1 / gstat idw()", w("gstat_idw") / w("ours_idw_t1")),
    ("seis krige idw (all cores) / gstat idw() call alone",
     result["gstat_idw"]["best_call"] / w("ours_idw_t0")),
    ("seis krige ordinary: --threads 1 / all cores (parallel speed-up)",
     w("ours_ok_t1") / w("ours_ok_t0")),
]:
    print(f"| {label} | {v:.2f} |")

j = result["ours_ok_t0"]["json"]
print(f"\nseis krige ordinary: systems_solved {j['systems_solved']}, systems_reused "
      f"{j['systems_reused']} ({j['systems_reused'] / nodes:.1%} of nodes reuse a factorisation), "
      f"unestimated {j['unestimated']}")

print("\n| Difference, seis krige - gstat, largest over the nodes | abs | gstat's range | "
      "/ range | nodes > 1e-4 range |\n|---|---:|---:|---:|---:|")
for file, label in [("compare_ok.json", "ordinary kriging"),
                    ("compare_ok_t1.json", "ordinary kriging (--threads 1)"),
                    ("compare_idw.json", "inverse distance")]:
    c = json.load(open(os.path.join(work, file)))
    for key in ("estimate", "variance"):
        if key in c:
            d = c[key]
            print(f"| {label}: {key} | {d['max_abs_diff']:.3g} | {d['range']:.4g} | "
                  f"{d['relative']:.3g} | {d['nodes_over_1e-4']} |")
            if d["nan_mismatch"]:
                print(f"|   ({d['nan_mismatch']} nodes NaN on one side only) | | | | |")

if full:
    f = parse("full_ok")
    fj = f["json"]
    size = int(open(os.path.join(runs, "full_ok.bytes")).read())
    gstat_rate = nodes / result["gstat_ok"]["wall"]
    gstat_call_rate = nodes / result["gstat_ok"]["best_call"]
    print(f"\nFull grid {fj['grid']['count']}: {fj['nodes']:,} nodes")
    print("| seis krige, ordinary (all cores), full grid | |\n|---|---:|")
    print(f"| whole process, s | {f['wall']:.1f} |")
    print(f"| its own \"seconds\" | {fj['seconds']:.1f} |")
    print(f"| nodes/s (whole process) | {fj['nodes'] / f['wall']:,.0f} |")
    print(f"| user s, sys s | {f['user']:.1f}, {f['sys']:.1f} |")
    print(f"| peak RSS, MiB | {f['rss_mib']:.0f} |")
    print(f"| work area, bytes | {size:,} ({size / 2**30:.2f} GiB) |")
    print(f"| systems solved / reused | {fj['systems_solved']:,} / {fj['systems_reused']:,} |")
    print(f"| gstat's estimated time at its small-grid whole-process rate, h | "
          f"{fj['nodes'] / gstat_rate / 3600:.1f} |")
    print(f"| gstat's estimated time at its krige() call rate, h | "
          f"{fj['nodes'] / gstat_call_rate / 3600:.1f} |")
    print(f"| estimated gstat time / ours | {fj['nodes'] / gstat_call_rate / f['wall']:.0f} |")
EOF
if [[ -n "${SEISVIEW_BENCH_DIR:-}" ]]; then
    echo "outputs in $work"
fi
