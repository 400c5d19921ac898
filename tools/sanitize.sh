#!/usr/bin/env bash
# tools/sanitize.sh — the sanitizer stage: installs clang if missing, configures build-san/
# with clang, ASan + UBSan and the libFuzzer targets (GLINT_FUZZ=ON; no Python module, no
# benchmarks), builds it, runs the CTest suite under the sanitizers and then the fuzz smoke
# runs (30 s per target). The suite leaves out the long tests listed in
# tools/sanitizers/ci-skip.txt. docs/testing.md describes the build; CI runs this after
# tools/test.sh.
#
#   bash tools/sanitize.sh [extra ctest arguments for the suite, e.g. -R ndf]
#
# Environment: GLINT_JOBS (default: nproc); GLINT_SANITIZE_SUITE=0 skips the suite,
# GLINT_SANITIZE_FUZZ=0 the fuzz smoke runs. Exits non-zero if any test or smoke run fails.
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."
repo_root=$(pwd -P)

# ---- 1. clang, its sanitizer and libFuzzer runtimes, llvm-symbolizer ----------------------
# shellcheck source=lib/packages.sh
source tools/lib/packages.sh
ensure_packages sanitize clang-14 libclang-rt-14-dev llvm-14

# ---- 2. configure + build build-san/ ------------------------------------------------------
build_dir=build-san
jobs=${GLINT_JOBS:-$(nproc 2>/dev/null || echo 2)}
log="$build_dir/build.log"
mkdir -p "$build_dir"
start=$SECONDS
echo "sanitize: building clang ASan+UBSan+libFuzzer into $build_dir/ with $jobs jobs (log: $log) ..."
# -O2 keeps the suite's renders affordable; line tables are enough for symbolized reports.
if ! { cmake -S . -B "$build_dir" -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo \
         "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -gline-tables-only" \
         -DGLINT_FUZZ=ON -DGLINT_SANITIZE=address,undefined \
         -DGLINT_BUILD_PYTHON=OFF -DGLINT_BUILD_BENCH=OFF &&
       cmake --build "$build_dir" -j"$jobs"; } >"$log" 2>&1; then
  tail -n 40 "$log" >&2
  echo "sanitize: error: the sanitizer build failed (full log: $log)" >&2
  exit 1
fi
echo "sanitize: build OK in $((SECONDS - start)) s"

# ---- 3. the suite, then the fuzz smoke runs -----------------------------------------------
# shellcheck source=sanitizers/env.sh
source tools/sanitizers/env.sh
status=0
if [[ "${GLINT_SANITIZE_SUITE:-1}" != 0 ]]; then
  start=$SECONDS
  # The suite without the long statistical and CLI tests (tools/sanitizers/ci-skip.txt).
  skip=$(grep -v -e '^#' -e '^$' tools/sanitizers/ci-skip.txt | paste -sd '|')
  ctest --test-dir "$build_dir" --output-on-failure -j"$jobs" --timeout 1200 --no-tests=error \
    -LE fuzz -E "$skip" "$@" || status=$?
  echo "sanitize: the suite under ASan+UBSan took $((SECONDS - start)) s (status $status)"
fi
if [[ "${GLINT_SANITIZE_FUZZ:-1}" != 0 ]]; then
  start=$SECONDS
  fuzz_status=0
  ctest --test-dir "$build_dir" --output-on-failure -j"$jobs" --no-tests=error -L fuzz || fuzz_status=$?
  echo "sanitize: the fuzz smoke runs took $((SECONDS - start)) s (status $fuzz_status)"
  ((fuzz_status == 0)) || status=$fuzz_status
fi
exit "$status"
