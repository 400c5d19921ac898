#!/usr/bin/env bash
# tools/main-job.sh — renders the default scene (scenes/scratched-plate.xml) into out/ with
# glints and, for the same wall time, with the plain path tracer (--glints off); then
# generates the bundled normal maps (once, cached) and renders an NDF image of each, plus
# two real third-party maps (tests/data/normalmaps).
# Expects a built build/glint: run it through `bash tools/run.sh`.
#
# Each image is P-bar (the footprint-filtered slope density, docs/method.md §5) over a window of
# half-vector slopes, for a footprint of sigma texels at the map's centre: the kind of
# picture in Yan et al. 2014. Logarithmic colour scale (4 decades).
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."

glint=build/glint
[[ -x "$glint" ]] || { echo "main-job: $glint not found: run bash tools/run.sh" >&2; exit 1; }

# ---- settings ------------------------------------------------------------------------
SIZE=2048
KINDS=(scratches brushed flakes bumps waves)
declare -A SEED=([scratches]=1 [brushed]=2 [flakes]=3 [bumps]=4 [waves]=5)
# Options of every `glint ndf` run, and per map (edit here).
NDF_OPTS=(--uv 0.5 0.5 --sigma 16 --size 256 --log)
declare -A KIND_OPTS=(
  [scratches]="--alpha 0.004"
  [brushed]="--alpha 0.004"
  [flakes]="--alpha 0 --dhalf 0.002"
  [bumps]="--alpha 0.01"
  [waves]="--alpha 0.01"
)
# Real third-party maps (copies in tests/data/normalmaps, see its README): file, options.
REAL_MAPS=(
  "tests/data/normalmaps/copper_brushed_normal.png|--alpha 0.004"
  "tests/data/normalmaps/ground010_normal_16bit_crop512.png|--alpha 0.01 --green-down"
)

cache=normalmaps/cache
out=out
mkdir -p "$cache" "$out"

# ---- 0. the default scene, and the plain path tracer for the same wall time ---------------
SCENE=scenes/scratched-plate.xml
echo "main-job: rendering $SCENE (glints; the 8k scratch map is generated on first use)"
log=$(mktemp)
trap 'rm -f "$log"' EXIT
"$glint" render "$SCENE" -o "$out/scratched-plate.exr" 2>&1 | tee "$log"
seconds=$(sed -n 's/.* spp in \([0-9.]*\) s .*/\1/p' "$log" | tail -1)
echo "main-job: the same scene with --glints off (plain normal mapping) for the same ${seconds:-30} s"
"$glint" render "$SCENE" --glints off --time "${seconds:-30}" -o "$out/scratched-plate-glints-off.exr"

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
  read -r -a opts <<<"${KIND_OPTS[$kind]}"
  "$glint" ndf --map "$cache/$kind-$SIZE.exr" "${NDF_OPTS[@]}" "${opts[@]}" -o "$out/ndf-$kind.exr"
  outputs+=("$out/ndf-$kind.exr")
done
for entry in "${REAL_MAPS[@]}"; do
  file=${entry%%|*}
  read -r -a opts <<<"${entry#*|}"
  name=$(basename "$file" .png)
  if [[ -f "$file" ]]; then
    echo "main-job: ndf of $file"
    "$glint" ndf --map "$file" "${NDF_OPTS[@]}" "${opts[@]}" -o "$out/ndf-$name.exr"
    outputs+=("$out/ndf-$name.exr")
  else
    echo "main-job: $file not found: skipping that real map"
  fi
done

echo "main-job: done. $SCENE rendered to $(pwd)/$out/scratched-plate.exr (and .png), the"
echo "main-job: plain path tracer's equal-time image to $(pwd)/$out/scratched-plate-glints-off.exr (and .png)."
echo "main-job: normal maps in $(pwd)/$cache/, NDF images (EXR, PNG preview beside each) in $(pwd)/$out/:"
printf '  %s\n' "${outputs[@]}"
