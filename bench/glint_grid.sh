#!/usr/bin/env bash
# bench/glint_grid.sh — glints against plain normal mapping (`--glints off`) over a grid of
# light sizes, roughnesses and footprint sizes, at equal time, on bench/scenes/glint-plate.xml
# (by default the real brushed-copper map). See bench/README.md.
#
#   bench/glint_grid.sh [options]
#
# Each cell renders glints and plain with the same spp for --seeds seeds; its noise is the
# RMS difference of two seeds' images / √2, averaged (in squares) over all seed pairs, and
# its equal-time ratio is (noise · √time) of plain over that of glints: above 1, glints have
# less noise at equal time. Both estimate the same image (the tests check that glints
# converge to --glints off), so the seed-to-seed noise is the error that remains.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
PROG=$(basename "$0")
# shellcheck source=bench/common.sh
source "$ROOT/bench/common.sh"

usage() {
  cat <<EOF
usage: $PROG [options]

options:
  --glint PATH    the glint binary (default: \$GLINT or $ROOT/build/glint)
  --map SPEC      the normal map (a file or a generator spec; default: the brushed copper map)
  --seeds N       seeds per cell, ≥ 2 (default 3)
  --res N         film resolution (default 256)
  --out DIR       output directory (default: out/glint-grid)
  --smoke         a 64² film, 2 seeds, 2 spp, three cells: checks the script, measures nothing
  -h, --help      this message

Cells (light angular radius, α, spp, tiling): 0.018 / 0.051 / 0.20 rad × α 0.005, 0.02
(32 spp) and 0.1 (8 spp) at tiling 1; 0.018 rad, α 0.02 at tiling 8 (16 spp) and 0.25
(32 spp). Outputs: <out>/grid.md (the table), the images and logs of every render.
EOF
}


GLINT_BIN=${GLINT:-$ROOT/build/glint}
MAP=""
SEEDS=3
RES=256
OUT=out/glint-grid
SMOKE=0
while [[ $# -gt 0 ]]; do
  case $1 in
    --glint) need_arg "$@"; GLINT_BIN=$2; shift 2 ;;
    --map) need_arg "$@"; MAP=$2; shift 2 ;;
    --seeds) need_arg "$@"; SEEDS=$2; shift 2 ;;
    --res) need_arg "$@"; RES=$2; shift 2 ;;
    --out) need_arg "$@"; OUT=$2; shift 2 ;;
    --smoke) SMOKE=1; shift ;;
    -h | --help) usage; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
[[ -x $GLINT_BIN ]] || die "glint binary not found or not executable: $GLINT_BIN"
[[ $SEEDS =~ ^[0-9]+$ && $SEEDS -ge 2 ]] || die "--seeds: expected an integer ≥ 2, got '$SEEDS'"
[[ $RES =~ ^[0-9]+$ && $RES -ge 8 ]] || die "--res: expected an integer ≥ 8, got '$RES'"
SCENE=$ROOT/bench/scenes/glint-plate.xml
mkdir -p "$OUT"

# name, light radius, light radiance, alpha, spp, tiling
CELLS=(
  "0.018rad-a0.005 0.064 2000 0.005 32 1" "0.018rad-a0.02 0.064 2000 0.02 32 1" "0.018rad-a0.1 0.064 2000 0.1 8 1"
  "0.051rad-a0.005 0.18 300 0.005 32 1" "0.051rad-a0.02 0.18 300 0.02 32 1" "0.051rad-a0.1 0.18 300 0.1 8 1"
  "0.20rad-a0.005 0.7 20 0.005 32 1" "0.20rad-a0.02 0.7 20 0.02 32 1" "0.20rad-a0.1 0.7 20 0.1 8 1"
  "0.018rad-a0.02-tiling8 0.064 2000 0.02 16 8" "0.018rad-a0.02-tiling0.25 0.064 2000 0.02 32 0.25"
)
if ((SMOKE)); then
  SEEDS=2 RES=64
  CELLS=("0.018rad-a0.02 0.064 2000 0.02 2 1" "0.20rad-a0.02 0.7 20 0.02 2 1" "0.018rad-a0.02-tiling0.25 0.064 2000 0.02 2 0.25")
fi

# render MODE NAME LR LE ALPHA SPP TILING SEED: prints the render time in seconds
render() {
  local mode=$1 name=$2 lr=$3 le=$4 a=$5 spp=$6 tiling=$7 seed=$8
  local out="$OUT/$name-$mode-$seed" args=(-D "res=$RES" -D "spp=$spp" -D "alpha=$a" -D "tiling=$tiling"
                                           -D "light_radius=$lr" -D "light_radiance=$le" --seed "$seed" --no-png)
  [[ -n $MAP ]] && args+=(-D "map=$MAP")
  [[ $mode == plain ]] && args+=(--glints off)
  "$GLINT_BIN" render "$SCENE" "${args[@]}" -o "$out.exr" >"$out.log" 2>&1 || die "render failed (log: $out.log)"
  grep -oE 'spp in [0-9.]+ s' "$out.log" | grep -oE '[0-9.]+' | head -n 1
}

# noise MODE NAME: the seed-pair RMS differences / √2, combined in squares
noise() {
  local mode=$1 name=$2 sum=0 pairs=0
  for ((i = 1; i <= SEEDS; ++i)); do
    for ((j = i + 1; j <= SEEDS; ++j)); do
      local r
      r=$("$GLINT_BIN" compare "$OUT/$name-$mode-$i.exr" "$OUT/$name-$mode-$j.exr" --json |
          python3 -c 'import json, sys; print(json.load(sys.stdin)["images"][0]["overall"]["rmse"])')
      sum=$(python3 -c "print($sum + $r * $r / 2)")
      pairs=$((pairs + 1))
    done
  done
  python3 -c "print(($sum / $pairs) ** 0.5)"
}

TABLE="$OUT/grid.md"
{
  echo "| cell | spp | glints: time (s), noise | plain: time (s), noise | equal-time ratio |"
  echo "|---|---|---|---|---|"
} >"$TABLE"
for cell in "${CELLS[@]}"; do
  read -r name lr le a spp tiling <<<"$cell"
  declare -A t=()
  for mode in glints plain; do
    total=0
    for ((s = 1; s <= SEEDS; ++s)); do
      total=$(python3 -c "print($total + $(render "$mode" "$name" "$lr" "$le" "$a" "$spp" "$tiling" "$s"))")
    done
    t[$mode]=$(python3 -c "print($total / $SEEDS)")
  done
  ng=$(noise glints "$name")
  np=$(noise plain "$name")
  python3 - "$name" "$spp" "${t[glints]}" "$ng" "${t[plain]}" "$np" >>"$TABLE" <<'PY'
import math, sys
name, spp = sys.argv[1], sys.argv[2]
tg, ng, tp, np_ = map(float, sys.argv[3:7])
if tg > 0 and tp > 0 and ng > 0:
    ratio = f"{(np_ * math.sqrt(tp)) / (ng * math.sqrt(tg)):.2f}"
else:
    ratio = "n/a (a render too short to time)"
print(f"| {name} | {spp} | {tg:.2f}, {ng:.4g} | {tp:.2f}, {np_:.4g} | {ratio} |")
PY
  note "$(tail -n 1 "$TABLE")"
done
note "wrote $TABLE"
cat "$TABLE"
