#!/usr/bin/env bash
# tools/main-job.sh — generates the bundled normal maps (once, cached) and renders an NDF
# image of each, plus one of the real copper map when shared/ is beside the repo.
# Expects a built build/glint: run it through `bash tools/run.sh`.
#
# SKELETON: the ndf options below are placeholders, to be filled in.
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."

glint=build/glint
[[ -x "$glint" ]] || { echo "main-job: $glint not found: run bash tools/run.sh" >&2; exit 1; }

# ---- settings ------------------------------------------------------------------------
SIZE=2048
KINDS=(scratches brushed flakes bumps waves)
declare -A SEED=([scratches]=1 [brushed]=2 [flakes]=3 [bumps]=4 [waves]=5)
# Options of every `glint ndf` run (edit here).
NDF_OPTS=()
REAL_MAP=../shared/data/normalmaps/copper_brushed_normal.png

cache=normalmaps/cache
out=out
mkdir -p "$cache" "$out"

# ---- 1. the bundled maps (generated once) -------------------------------------------------
for kind in "${KINDS[@]}"; do
  map="$cache/$kind-$SIZE.exr"
  if [[ -f "$map" ]]; then
    echo "main-job: $map exists, kept"
    continue
  fi
  echo "main-job: generating $map"
  "$glint" normalmap "$kind" --size "$SIZE" --seed "${SEED[$kind]}" -o "$map"
done

# ---- 2. NDF images ---------------------------------------------------------------------
outputs=()
for kind in "${KINDS[@]}"; do
  echo "main-job: ndf of $kind"
  "$glint" ndf --map "$cache/$kind-$SIZE.exr" "${NDF_OPTS[@]}" -o "$out/ndf-$kind.exr"
  outputs+=("$out/ndf-$kind.exr")
done
if [[ -f "$REAL_MAP" ]]; then
  echo "main-job: ndf of $REAL_MAP"
  "$glint" ndf --map "$REAL_MAP" "${NDF_OPTS[@]}" -o "$out/ndf-copper_brushed.exr"
  outputs+=("$out/ndf-copper_brushed.exr")
else
  echo "main-job: $REAL_MAP not found: skipping the real map"
fi

echo "main-job: done. Normal maps in $(pwd)/$cache/, NDF images (EXR, PNG preview beside each) in $(pwd)/$out/:"
printf '  %s\n' "${outputs[@]}"
