#!/usr/bin/env bash
# tools/test.sh — the test command: setup + Release build (tools/setup.sh), then the whole
# CTest suite (GoogleTest cases + install/consumer check). Exits with ctest's status.
#
#   bash tools/test.sh [extra ctest arguments, e.g. -R ndf]
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash tools/setup.sh

status=0
ctest --test-dir build --output-on-failure -j2 --timeout 600 --no-tests=error "$@" || status=$?
exit "$status"
