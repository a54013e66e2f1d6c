#!/usr/bin/env bash
# The workstation on its default survey. Installs what it needs, builds, makes the default survey
# with `seis synth` and its work area with `seis convert` (each once), and opens the window on it.
# With no display it says so, renders the default view offscreen with `seis render` and prints
# the PNG's path.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/setup.sh"
SEISVIEW_TARGETS="seis seisview" "$root/scripts/build.sh" "$root/build" >&2
seis=$root/build/src/tools/seis
survey=$root/data/default-survey.sgy
workarea=$root/data/default-survey
if [[ ! -f $survey ]]; then
  "$seis" synth "$survey" --inlines 120 --crosslines 100 --samples 300 --seed 1 >&2
fi
if [[ ! -f $workarea/workarea.json ]]; then
  "$seis" convert "$survey" "$workarea" >&2
fi
if [[ -n ${DISPLAY:-} ]]; then
  exec "$root/build/src/app/seisview" "$workarea"
fi
png=$root/build/default-view.png
echo "seisview: no DISPLAY, so no window; rendering the default view offscreen instead" >&2
# The window's default view of this survey: the three slices through the middle and the volume,
# time scaled so that the volume is 0.6 times as deep as it is wide.
"$seis" render "$workarea" -o "$png" --size 1280x800 --inline 1060 --crossline 2050 --time 600 \
  --vertical-scale 0.06 >&2
echo "$png"
