#!/usr/bin/env bash
# Installs what it needs, builds seisview and runs every test; then builds everything again with
# AddressSanitizer and UndefinedBehaviorSanitizer (benchmarks aside) and runs the tests again;
# then builds the fuzz targets with clang and runs each for a few seconds (scripts/fuzz.sh).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/setup.sh"

"$root/scripts/build.sh" "$root/build"
ctest --test-dir "$root/build" --output-on-failure -j2

"$root/scripts/build.sh" "$root/build-sanitize" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DSEISVIEW_SANITIZE=ON -DSEISVIEW_BUILD_BENCH=OFF
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir "$root/build-sanitize" --output-on-failure -j2

# A smoke run of every fuzz target, 10 s each: about 80 s with the seeds (docs/fuzzing.md).
# A fixed seed: the same mutations each run, so that a finding in CI is one anyone can repeat.
SEISVIEW_FUZZ_SEED=1 "$root/scripts/fuzz.sh" 10
