#!/usr/bin/env bash
# tests/fuzz/run_long.sh — a long libFuzzer run of one target of a GLINT_FUZZ=ON build: until
# RUNS executions or SECONDS of wall time, whichever comes first, at the lowest CPU
# priority, with the sanitizer options of tools/sanitizers/env.sh. The corpus grows in
# BUILD/tests/fuzz/long/<entry>/corpus (seeded from the collected seeds), crashes, hangs and
# leaks land in .../artifacts/, the whole log in .../log.txt; the last lines of the log
# (libFuzzer's final `#N DONE cov: ft: corp:` line and -print_final_stats) are printed.
#
#   bash tests/fuzz/run_long.sh BUILD ENTRY [SECONDS=3600] [RUNS=10000000]
set -euo pipefail

build=$1
entry=$2
seconds=${3:-3600}
runs=${4:-10000000}
src=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd -P)
# shellcheck source=../../tools/sanitizers/env.sh
source "$src/tools/sanitizers/env.sh"

fuzz_dir="$build/tests/fuzz"
out="$fuzz_dir/long/$entry"
mkdir -p "$out/corpus" "$out/artifacts"
dict=()
[[ -f "$src/tests/fuzz/dict/$entry.dict" ]] && dict=(-dict="$src/tests/fuzz/dict/$entry.dict")
start=$(date -u +%FT%TZ)
status=0
nice -n 19 "$fuzz_dir/fuzz_$entry" -max_total_time="$seconds" -runs="$runs" -timeout=10 -rss_limit_mb=2048 \
  -print_final_stats=1 "${dict[@]}" -artifact_prefix="$out/artifacts/" \
  "$out/corpus" "$fuzz_dir/seeds/$entry" >"$out/log.txt" 2>&1 || status=$?
echo "fuzz_$entry: started $start, ended $(date -u +%FT%TZ), status $status, corpus $(ls "$out/corpus" | wc -l) files"
grep -aE '^#[0-9]+[[:space:]]+(DONE|pulse|NEW|REDUCE)' "$out/log.txt" | tail -n 1 || true
grep -aE '^stat::|SUMMARY|ERROR|fuzz check' "$out/log.txt" || true
ls "$out/artifacts"
exit "$status"
