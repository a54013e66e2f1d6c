#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan) and runs each for SECONDS (default 60):
#   scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]
# in $SEISVIEW_FUZZ_BUILD (default build-fuzz/). The seed corpus is made at run time from the
# shared data (../shared/data beside the checkout: heads of its SEG-Y files, its CSV files and
# tables) and fuzz/seeds/; what a run finds stays in BUILD/corpus/TARGET for the next run.
# Fails when a target found a crash, a leak, a hang or a memory blow-up; the input is saved
# under BUILD/crashes/TARGET/. docs/fuzzing.md says more.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seconds=${1:-60}
shift || true
build=${SEISVIEW_FUZZ_BUILD:-$root/build-fuzz}
shared=$root/../shared/data
targets=("$@")
if ((${#targets[@]} == 0)); then
  targets=(segy manifest workarea borehole transfer_preset)
fi

# clang and its libFuzzer runtime, only when missing (scripts/setup.sh installs them too).
missing=()
for package in clang libclang-rt-14-dev; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done
if ((${#missing[@]})); then
  echo "seisview fuzz: installing ${missing[*]}" >&2
  sudo=
  if [[ $(id -u) -ne 0 ]]; then
    sudo=sudo
  fi
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

generator=()
if command -v ninja >/dev/null 2>&1; then
  generator=(-G Ninja)
fi
if [[ ! -f $build/CMakeCache.txt ]]; then
  CC=clang CXX=clang++ cmake -S "$root" -B "$build" "${generator[@]}" \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSEISVIEW_BUILD_FUZZERS=ON -DSEISVIEW_WITH_VTK=OFF \
    -DSEISVIEW_BUILD_BENCH=OFF -DBUILD_TESTING=OFF
fi
start=$(date +%s)
cmake --build "$build" -j"${SEISVIEW_FUZZ_JOBS:-2}" --target seisview_fuzzers
echo "seisview fuzz: built in $(($(date +%s) - start)) s" >&2

# Seeds: made afresh each run (the shared data is never copied into the repository).
seeds=$build/seeds
rm -rf "$seeds"
for target in "${targets[@]}"; do
  mkdir -p "$seeds/$target" "$build/corpus/$target" "$build/crashes/$target"
  if [[ -d $root/fuzz/seeds/$target ]]; then
    cp "$root/fuzz/seeds/$target"/* "$seeds/$target/"
  fi
done
n=0
if [[ -d $seeds/segy && -d $shared/segy ]]; then
  # The headers and the first traces of each file: enough for the geometry, small to mutate.
  while IFS= read -r -d '' file; do
    n=$((n + 1))  # not in the redirection: that is expanded in head's process
    head -c 12288 "$file" >"$seeds/segy/shared-$n.sgy"
  done < <(find "$shared/segy" -type f \( -name '*.sgy' -o -name '*.segy' -o -name '*.su' \
    -o -name '*_first_trace' \) -print0)
fi
if [[ -d $seeds/borehole && -d $shared/borehole ]]; then
  # The entry's first byte picks the options: 0 a .csv, 2 a .tops (a striplog), 4 a .txt.
  while IFS= read -r -d '' file; do
    case $file in
      *.tops) option='\002' ;;
      *.txt) option='\004' ;;
      *) option='\000' ;;
    esac
    n=$((n + 1))
    { printf "$option"; head -n 60 "$file"; } >"$seeds/borehole/shared-$n.bin"
  done < <(find "$shared/borehole" -type f \( -name '*.csv' -o -name '*.tops' -o -name '*.txt' \) \
    -print0)
fi
# Work areas made by scripts/run.sh or by hand in data/: their manifests.
if [[ -d $seeds/manifest && -d $root/data ]]; then
  while IFS= read -r -d '' file; do
    n=$((n + 1))
    cp "$file" "$seeds/manifest/data-$n.json"
  done < <(find "$root/data" -name workarea.json -size -64k -print0)
fi

# A UBSan finding with its stack, so that the log says where.
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1}
failed=()
for target in "${targets[@]}"; do
  dict=()
  case $target in
    segy) dict=(-dict="$root/fuzz/segy.dict") ;;
    manifest | workarea | transfer_preset) dict=(-dict="$root/fuzz/json.dict") ;;
  esac
  echo "seisview fuzz: $target for $seconds s" >&2
  log=$build/fuzz-$target.log
  # SEISVIEW_FUZZ_SEED fixes the mutations' random sequence (CI's smoke); 0, the default, is
  # libFuzzer's own random seed.
  if ! "$build/fuzz/fuzz_$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -seed="${SEISVIEW_FUZZ_SEED:-0}" \
    -print_final_stats=1 "${dict[@]}" -artifact_prefix="$build/crashes/$target/" \
    "$build/corpus/$target" "$seeds/$target" >"$log" 2>&1; then
    failed+=("$target")
    tail -n 60 "$log" >&2
  fi
  grep -E '^#[0-9]+.*(DONE|cov:)' "$log" | tail -n 1 >&2 || true
  grep -E '^stat::' "$log" >&2 || true
done

if ((${#failed[@]})); then
  for target in "${failed[@]}"; do
    echo "seisview fuzz: $target FAILED; the input is in $build/crashes/$target/," \
      "the log in $build/fuzz-$target.log" >&2
    ls -l "$build/crashes/$target/" >&2
  done
  echo "seisview fuzz: reproduce with $build/fuzz/fuzz_TARGET INPUT; fix the parser and add" \
    "the input to tests/fuzz/regressions/TARGET/" >&2
  exit 1
fi
echo "seisview fuzz: no findings in ${targets[*]}" >&2
