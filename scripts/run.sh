#!/usr/bin/env bash
# The workstation on its default survey. Installs what it needs, builds, makes the default survey
# with `seis synth` (once), and opens it. Until the Qt window lands, it scans and describes the
# survey.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/setup.sh"
SEISVIEW_TARGETS=seis "$root/scripts/build.sh" "$root/build" >&2
seis=$root/build/src/tools/seis
survey=$root/data/default-survey.sgy
if [[ ! -f $survey ]]; then
  "$seis" synth "$survey" --inlines 120 --crosslines 100 --samples 300 --seed 1 >&2
fi
"$seis" scan "$survey"
"$seis" headers "$survey" --text | head -8
