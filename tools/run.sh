#!/usr/bin/env bash
# tools/run.sh — the main job: setup + Release build (tools/setup.sh), then
# tools/main-job.sh (normal maps into normalmaps/cache/, NDF images into out/).
#
#   bash tools/run.sh [arguments passed on to tools/main-job.sh]
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash tools/setup.sh
exec bash tools/main-job.sh "$@"
