#!/usr/bin/env bash
# bench/throughput.sh — the glint throughput benchmark: 1024² at 50 spp of a plane with an
# 8192² normal map under a point light (bench/scenes/throughput-plane.xml), smooth (α = 0,
# target ≤ 72 s on the 2-core machine) and rough (α = 0.005, target ≤ 160 s), for a list of
# map kinds. Writes out/throughput/summary.md. See bench/README.md.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
PROG=$(basename "$0")
# shellcheck source=bench/common.sh
source "$ROOT/bench/common.sh"

usage() {
  cat <<EOF
usage: $PROG [options]

Renders bench/scenes/throughput-plane.xml (glints on) for every map × alpha and tabulates
render time, Msamples/s, peak memory and the renderer's NDF query statistics.

options:
  --res N           film resolution (default 1024)
  --spp N           samples per pixel (default 50)
  --maps LIST       comma-separated map kinds or full generator specs (default
                    scratches,bumps); a bare kind K becomes K:<map-size>:seed=3
  --map-size N      size of maps given as bare kinds (default 8192)
  --alphas LIST     comma-separated GGX roughnesses (default 0,0.005)
  --materials LIST  comma-separated conductor (the light in front) and dielectric (BK7,
                    the light behind the plane: the paper's Fig. 12 kind); default both
  --quick           smoke test: --res 64 --spp 2 --map-size 1024 (unless given)
  --scene FILE      scene (default bench/scenes/throughput-plane.xml; needs \$res, \$spp,
                    \$map, \$alpha defaults)
  --out DIR         output directory (default out/throughput)
  --threads N       render threads (default: all cores)
  --glint PATH      the glint binary (default: \$GLINT or $ROOT/build/glint)
  -h, --help        this message

environment: GLINT (binary), GLINT_MAP_CACHE (default $ROOT/normalmaps/cache).
The first use of an 8192² map generates it into the map cache (~30 s on 2 cores, plus
writing a 0.2-0.8 GB EXR); that is load time, not render time.
EOF
}


GLINT_BIN=${GLINT:-$ROOT/build/glint}
RES="" SPP="" MAP_SIZE="" MAPS="scratches,bumps" ALPHAS="0,0.005" MATERIALS="conductor,dielectric" QUICK=0
SCENE=$ROOT/bench/scenes/throughput-plane.xml
OUTDIR=$ROOT/out/throughput
THREADS=""

while [[ $# -gt 0 ]]; do
  case $1 in
    --res) need_arg "$@"; RES=$2; shift 2 ;;
    --spp) need_arg "$@"; SPP=$2; shift 2 ;;
    --maps) need_arg "$@"; MAPS=$2; shift 2 ;;
    --map-size) need_arg "$@"; MAP_SIZE=$2; shift 2 ;;
    --alphas) need_arg "$@"; ALPHAS=$2; shift 2 ;;
    --materials) need_arg "$@"; MATERIALS=$2; shift 2 ;;
    --quick) QUICK=1; shift ;;
    --scene) need_arg "$@"; SCENE=$2; shift 2 ;;
    --out) need_arg "$@"; OUTDIR=$2; shift 2 ;;
    --threads) need_arg "$@"; THREADS=$2; shift 2 ;;
    --glint) need_arg "$@"; GLINT_BIN=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) die "unknown argument '$1' (see $PROG --help)" ;;
  esac
done
if (( QUICK )); then
  RES=${RES:-64} SPP=${SPP:-2} MAP_SIZE=${MAP_SIZE:-1024}
fi
RES=${RES:-1024} SPP=${SPP:-50} MAP_SIZE=${MAP_SIZE:-8192}

[[ -x $GLINT_BIN ]] || die "glint binary not found or not executable: $GLINT_BIN (build it, or set GLINT=... / --glint PATH)"
[[ -f $SCENE ]] || die "scene file not found: $SCENE"
for v in RES SPP MAP_SIZE; do
  opt=${v,,}; opt=${opt//_/-}
  [[ ${!v} =~ ^[0-9]+$ ]] && (( ${!v} > 0 )) || die "--$opt: expected a positive integer, got '${!v}'"
done
[[ -z $THREADS ]] || { [[ $THREADS =~ ^[0-9]+$ ]] && (( THREADS > 0 )); } || die "--threads: expected a positive integer, got '$THREADS'"
IFS=, read -r -a MAP_LIST <<<"$MAPS"
IFS=, read -r -a ALPHA_LIST <<<"$ALPHAS"
IFS=, read -r -a MATERIAL_LIST <<<"$MATERIALS"
for mat in "${MATERIAL_LIST[@]}"; do
  [[ $mat == conductor || $mat == dielectric ]] || die "--materials: '$mat' is neither conductor nor dielectric"
done
(( ${#MAP_LIST[@]} > 0 )) || die "--maps: empty list"
(( ${#ALPHA_LIST[@]} > 0 )) || die "--alphas: empty list"
for a in "${ALPHA_LIST[@]}"; do
  [[ $a =~ ^[0-9]*\.?[0-9]+([eE][-+]?[0-9]+)?$ ]] || die "--alphas: '$a' is not a number >= 0"
done

SCENE=$(cd "$(dirname "$SCENE")" && pwd)/$(basename "$SCENE")
mkdir -p "$OUTDIR"
OUTDIR=$(cd "$OUTDIR" && pwd)
export GLINT_MAP_CACHE=${GLINT_MAP_CACHE:-$ROOT/normalmaps/cache}
mkdir -p "$GLINT_MAP_CACHE"

# The throughput targets hold for the full configuration only (1024², 50 spp, 8192² maps).
target_for() {
  [[ $RES == 1024 && $SPP == 50 ]] || { echo "—"; return; }
  case $2 in *:8192*) ;; *) echo "—"; return ;; esac
  case $1 in 0|0.0) echo "≤ 36 s" ;; 0.005) echo "≤ 80 s" ;; *) echo "—" ;; esac
}

HEADER="| map | material | α | film | spp | render time (s) | wall (s) | load (s) | Msamples/s | peak memory (MiB) | NDF queries | target |
|---|---|---|---|---|---|---|---|---|---|---|---|"
ROWS=()
NDF_LINES=()
note "glint $GLINT_BIN, scene $SCENE, ${RES}², $SPP spp, maps: ${MAP_LIST[*]}, alphas: ${ALPHA_LIST[*]}"

for m in "${MAP_LIST[@]}"; do
  m=${m// /}
  [[ -n $m ]] || continue
  if [[ $m == *:* ]]; then spec=$m; else spec="$m:$MAP_SIZE:seed=3"; fi
  kind=${spec%%:*} rest=${spec#*:} size=${rest%%:*}
  # cache files are named <kind>_<size>_<keys>.g<N>.exr (normalmaps/README.md)
  if ! compgen -G "$GLINT_MAP_CACHE/${kind}_${size}_*.exr" >/dev/null; then
    note "note: $spec is not in $GLINT_MAP_CACHE yet: the first render generates it"
    (( size < 4096 )) || note "      (an ${size}² map: ~30 s of generation plus writing a 0.2-0.8 GB EXR; not counted as render time)"
  fi
  for mat in "${MATERIAL_LIST[@]}"; do
  for a in "${ALPHA_LIST[@]}"; do
    tag=$(tr ':=' '_-' <<<"$spec")_${mat}_a$a
    out=$OUTDIR/$tag.exr log=$OUTDIR/$tag.log
    args=(-D "res=$RES" -D "spp=$SPP" -D "map=$spec" -D "alpha=$a" -D "material=$mat" --glints on --no-png)
    [[ $mat == dielectric ]] && args+=(-D "light_z=-2.2")
    [[ -z $THREADS ]] || args+=(--threads "$THREADS")
    note "rendering $spec, $mat, alpha $a: $GLINT_BIN render $SCENE ${args[*]} -o $out"
    t0=$(date +%s.%N)
    if ! "$GLINT_BIN" render "$SCENE" "${args[@]}" -o "$out" 2>&1 | tee "$log" >&2; then
      die "render failed for $spec, alpha $a (log: $log)"
    fi
    t1=$(date +%s.%N)
    wall=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }')
    clean=$(tr '\r' '\n' < "$log")
    line=$(grep -E '^glint: wrote ' <<<"$clean" | tail -n 1) || die "no 'glint: wrote ...' summary line in $log"
    re='([0-9]+)x([0-9]+), ([0-9]+) spp in ([0-9.]+) s \(([0-9.]+) Msamples/s.*peak memory ([0-9.]+) MiB'
    [[ $line =~ $re ]] || die "cannot parse the summary line in $log: $line"
    w=${BASH_REMATCH[1]} h=${BASH_REMATCH[2]} spp=${BASH_REMATCH[3]}
    secs=${BASH_REMATCH[4]} msps=${BASH_REMATCH[5]} mem=${BASH_REMATCH[6]}
    load=$(sed -nE 's/.* loaded in ([0-9.]+) s.*/\1/p' <<<"$clean" | tail -n 1)
    ndf=$(grep -E '^glint: ndf queries:' <<<"$clean" | tail -n 1 || true)
    if [[ -n $ndf ]]; then
      NDF_LINES+=("$spec $mat α=$a: $ndf")
      ndf_cell=${ndf#glint: ndf queries:}
      ndf_cell=$(sed -E 's/^ +//; s/\|/\\|/g' <<<"$ndf_cell")
    else
      ndf_cell="(not reported)"
    fi
    ROWS+=("| \`$spec\` | $mat | $a | ${w}×${h} | $spp | $secs | $wall | ${load:-?} | $msps | $mem | $ndf_cell | $(target_for "$a" "$spec") |")
    note "done: $spec $mat alpha $a: $secs s render ($wall s wall), $msps Msamples/s, peak $mem MiB"
    [[ -z $ndf ]] || note "      $ndf"
  done
  done
done

{
  echo "Throughput benchmark: \`$(basename "$SCENE")\`, glints on, ${RES}², $SPP spp, $(nproc) cores ($(date -u '+%Y-%m-%d %H:%M UTC'))."
  echo
  echo "$HEADER"
  printf '%s\n' "${ROWS[@]}"
  if (( ${#NDF_LINES[@]} > 0 )); then
    echo
    echo "Renderer NDF statistics lines:"
    echo
    printf '    %s\n' "${NDF_LINES[@]}"
  fi
} > "$OUTDIR/summary.md"
note "wrote $OUTDIR/summary.md"
cat "$OUTDIR/summary.md"
