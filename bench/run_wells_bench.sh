#!/usr/bin/env bash
# The well store against the databases' own bulk loaders, and kriging from a store against
# kriging from the CSV file, in one run: the seed system's 500 boreholes (85,000 samples,
# bench/krige_boreholes.cpp) imported into an SQLite file and into a PostgreSQL server of the
# benchmark's own, and read back by `seis krige` on a grid of 8 nodes, so that reading dominates.
#
#   bench/run_wells_bench.sh [BUILD_DIR]
#
# Builds nothing: BUILD_DIR (default: build) must hold src/tools/seis and bench/krige_boreholes.
# Needs sqlite3 (Debian's sqlite3), PostgreSQL's initdb, pg_ctl and psql (Debian's postgresql).
# Environment: SEISVIEW_BENCH_REPEATS (default 3; each contender's best round is reported).
#
# The peers, as their users load a CSV: `sqlite3 DB ".import --csv FILE TABLE"` into a table of
# the same columns (one transaction, as .import does), and psql's `\copy TABLE FROM FILE CSV
# HEADER` into a table of the same columns on the same server. They load rows; seis wells import
# also parses and checks every number, groups the samples into wells, and keeps the import's
# record. The server runs with fsync off (as the tests' does) for every contender alike.
set -euo pipefail

build=$(cd "${1:-build}" && pwd)
seis="$build/src/tools/seis"
generator="$build/bench/krige_boreholes"
repeats=${SEISVIEW_BENCH_REPEATS:-3}
for tool in "$seis" "$generator"; do
  [[ -x $tool ]] || { echo "run_wells_bench: $tool is not built" >&2; exit 1; }
done
pgbin=$(ls -d /usr/lib/postgresql/*/bin 2>/dev/null | sort -V | tail -1)
[[ -x $pgbin/initdb ]] || { echo "run_wells_bench: no PostgreSQL (apt-get install postgresql)" >&2; exit 1; }
command -v sqlite3 >/dev/null || { echo "run_wells_bench: no sqlite3 (apt-get install sqlite3)" >&2; exit 1; }

work=$(mktemp -d /tmp/seisview-wells-bench-XXXXXX)
chmod 755 "$work"
as=()
if [[ $(id -u) -eq 0 ]]; then
  as=(runuser -u nobody --)  # initdb refuses root
fi
cleanup() {
  "${as[@]}" "$pgbin/pg_ctl" -D "$work/pg" -m immediate stop >/dev/null 2>&1 || true
  rm -rf "$work"
}
trap cleanup EXIT

"$generator" "$work/samples.csv" 2>/dev/null
rows=$(($(wc -l <"$work/samples.csv") - 1))

mkdir -p "$work/pg" "$work/socket"
if [[ ${#as[@]} -gt 0 ]]; then chown nobody "$work/pg" "$work/socket"; fi
"${as[@]}" "$pgbin/initdb" -D "$work/pg" -A trust -U bench --no-sync -E UTF8 --locale=C >/dev/null
"${as[@]}" "$pgbin/pg_ctl" -D "$work/pg" -w -l "$work/socket/log" \
  -o "-c listen_addresses='' -c unix_socket_directories=$work/socket -c fsync=off -p 5499" \
  start >/dev/null
psql_run() { "${as[@]}" "$pgbin/psql" -h "$work/socket" -p 5499 -U bench -q -v ON_ERROR_STOP=1 "$@"; }
uri_of() { echo "postgresql://bench@/$1?host=$work/socket&port=5499"; }

seconds() {  # best of $repeats wall-clock seconds of "$@", each round after `reset`
  local best="" start end t
  for ((r = 0; r < repeats; r++)); do
    reset
    start=$(date +%s.%N)
    "$@" >/dev/null
    end=$(date +%s.%N)
    t=$(echo "$end - $start" | bc -l)
    if [[ -z $best ]] || (($(echo "$t < $best" | bc -l))); then best=$t; fi
  done
  printf '%.3f' "$best"
}

cp "$work/samples.csv" "$work/peer.csv"
chmod 644 "$work/samples.csv" "$work/peer.csv"
columns="well TEXT, x DOUBLE PRECISION, y DOUBLE PRECISION, z DOUBLE PRECISION, value DOUBLE PRECISION"

reset() { rm -f "$work/store.sqlite"; }
t_sqlite=$(seconds "$seis" wells import "$work/samples.csv" "$work/store.sqlite")
reset() { rm -f "$work/peer.sqlite"; sqlite3 "$work/peer.sqlite" "CREATE TABLE samples ($columns)"; }
t_sqlite_peer=$(seconds sqlite3 "$work/peer.sqlite" ".import --csv --skip 1 $work/peer.csv samples")

reset() { psql_run -d postgres -c "DROP DATABASE IF EXISTS store" -c "CREATE DATABASE store"; }
t_pg=$(seconds "$seis" wells import "$work/samples.csv" "$(uri_of store)")
reset() {
  psql_run -d postgres -c "DROP DATABASE IF EXISTS peer" -c "CREATE DATABASE peer"
  psql_run -d peer -c "CREATE TABLE samples ($columns)"
}
t_pg_peer=$(seconds psql_run -d peer -c "\\copy samples FROM '$work/peer.csv' CSV HEADER")

# Reading back: seis krige on 8 nodes, from the file and from each store (both left as imported).
reset() { :; }
"$seis" wells import "$work/samples.csv" "$work/store.sqlite" >/dev/null 2>&1 || true
psql_run -d postgres -c "DROP DATABASE IF EXISTS store" -c "CREATE DATABASE store"
"$seis" wells import "$work/samples.csv" "$(uri_of store)" >/dev/null
krige() { rm -rf "$work/area"; "$seis" krige "$1" "$work/area" --grid 2,2,2 --method idw "${@:2}"; }
t_krige_csv=$(seconds krige "$work/samples.csv")
t_krige_sqlite=$(seconds krige "$work/store.sqlite" --property value)
t_krige_pg=$(seconds krige "$(uri_of store)" --property value)

ratio() { printf '%.2f' "$(echo "$1 / $2" | bc -l)"; }
cat <<EOF
machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')
samples: $rows rows of well,x,y,z,value (500 wells), best of $repeats rounds
import into SQLite:      seis wells import ${t_sqlite} s, sqlite3 .import ${t_sqlite_peer} s  (x$(ratio "$t_sqlite" "$t_sqlite_peer"))
import into PostgreSQL:  seis wells import ${t_pg} s, psql \\copy ${t_pg_peer} s  (x$(ratio "$t_pg" "$t_pg_peer"))
seis krige (8 nodes):    from the CSV ${t_krige_csv} s, from SQLite ${t_krige_sqlite} s (x$(ratio "$t_krige_sqlite" "$t_krige_csv")), from PostgreSQL ${t_krige_pg} s (x$(ratio "$t_krige_pg" "$t_krige_csv"))
EOF
