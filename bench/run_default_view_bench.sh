#!/usr/bin/env bash
# The window's default view (issue 17) through `seis render`: seisview's ray caster against VTK's
# fixed-point and GPU mappers on the same threads, still frames at 512^2 and 1024^2 with their
# error against the reference renderer, then turning a 512^3 survey at 800 x 600 with the
# window's interactive settings.
#
#   bench/run_default_view_bench.sh [BUILD_DIR] [WORK]    (defaults: build; a temporary folder)
#
# Makes 256^3 and 512^3 surveys in WORK (seis synth --format ieee, seis convert; 0.6 GiB), the
# reference images once (minutes: the exact renderer), and keeps them there for the next run.
# As root, each renderer starts from the same memory state: the page cache dropped and memory
# compacted, so that every renderer finds huge pages (a full page cache hurts VTK's fixed-point
# mapper more than the ray caster). Prints one line a measurement.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$(cd "${1:-$repo/build}" && pwd)"
work="${2:-$(mktemp -d)}"
seis="$build/src/tools/seis"
[[ -x "$seis" ]] || { echo "run_default_view_bench: $seis is missing" >&2; exit 1; }
cd "$work"
lscpu | grep "Model name"; uptime

clean() {
    if [[ $(id -u) == 0 ]]; then
        sync; echo 3 > /proc/sys/vm/drop_caches; echo 1 > /proc/sys/vm/compact_memory
    fi
}
field() { /usr/bin/python3 -c "import json,sys; j=json.load(sys.stdin); print(*[eval(e, {'j': j, 'round': round}) for e in sys.argv[1:]])" "$@"; }

for n in 256 512; do
    if [[ ! -d wa$n ]]; then
        "$seis" synth s$n.sgy --format ieee --inlines $n --crosslines $n --samples $n >/dev/null
        "$seis" convert s$n.sgy wa$n >/dev/null
        rm s$n.sgy
    fi
    for size in 512x512 1024x1024; do
        [[ -f ref-$n-$size.png ]] || "$seis" render wa$n -o ref-$n-$size.png --size $size --renderer reference >/dev/null
        for r in improved vtk-fixed vtk-gpu; do
            clean
            echo -n "$n^3 $size "
            "$seis" render wa$n -o $r-$n-$size.png --size $size --renderer $r --frames 3 --json \
                --reference ref-$n-$size.png |
                field "j['renderer']" "j['threads']" "round(j['ms_per_frame'], 1)" "round(j['reference']['rmse'], 3)"
        done
    done
done
clean
"$seis" render wa512 -o still800.png --size 800x600 --frames 3 --json | field "'still 512^3 800x600'" "round(j['ms_per_frame'], 1)"
for i in 1 2; do
    clean
    "$seis" render wa512 -o orbit800.png --size 800x600 --interactive --orbit --frames 36 --json --reference still800.png |
        field "'orbit 512^3 800x600 ms'" "round(j['ms_per_frame'], 1)" "'still'" "round(j['still_ms'], 1)" "'psnr'" "round(j['reference']['psnr'], 2)" "'fastest'" "round(min(j['frame_ms']), 1)" "'slowest'" "round(max(j['frame_ms']), 1)"
done
uptime
