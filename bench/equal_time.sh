#!/usr/bin/env bash
# bench/equal_time.sh — equal-time comparison of a technique on vs off for one scene:
# glints (--glints on|off, against a high-spp `--glints off` reference) or caustic NEE
# (--snee on|off, against a high-spp `--snee on` reference: the plain path tracer cannot
# converge caustics of small or delta lights). See bench/README.md.
#
#   bench/equal_time.sh [options] SCENE.xml
#
# Steps: (a) reference (--glints off, --ref-spp samples as two independent halves with seeds
# S and S + 1, merged; reused when <outdir>/reference-{a,b}.exr exist and the sidecar
# reference.key matches), (b) glints on with --time T, (c) glints off with --time T,
# (d) glint compare --ref-halves ... --json (errors also corrected for the reference's own
# noise, image_compare.h), (e) PNG crops ref | on | off, (f) a Markdown summary row
# (<outdir>/summary.md).
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
PROG=$(basename "$0")
# shellcheck source=bench/common.sh
source "$ROOT/bench/common.sh"

usage() {
  cat <<EOF
usage: $PROG [options] SCENE.xml

Equal-time comparison of a technique on and off (both with --time T, which includes the
caustic precomputation): glints (--glints on|off, against a --glints off reference) or
caustic NEE (--snee on|off, against a --snee on reference) at high spp.

options:
  -D NAME=VALUE      scene define for all three renders (repeatable)
  --res N            film resolution (adds -D res=N; the scene needs a \$res default)
  --technique T      glints (default) or snee: the flag the two test renders differ in
  --time T           time budget of each test render, seconds (default: \$TIME or 60)
  --ref-spp N        reference samples per pixel, both halves together (default: \$REF_SPP
                     or 8192)
  --ref FILE         use this existing reference EXR instead of rendering one (no
                     noise correction)
  --ref-halves A,B   use these two independent renders as the reference (their mean) and
                     correct the errors for its noise; e.g. glint merge outputs of seeds
  --force-ref        re-render the reference even if its key matches
  --seed S           seed of the two test renders (default 1)
  --ref-seed S       seed of the reference's first half (the second: S + 1); both must
                     differ from --seed (default 1000003)
  --out DIR          output directory (default: out/equal-time/<scene-stem>)
  --crop X,Y,W,H     a crop rectangle for the PNG comparisons (up to 3; default: the
                     centre quarter of the frame)
  --zoom K           nearest-neighbour upscale of the crops (default 4)
  --exposure STOPS   exposure of all PNGs (default 0)
  --threads N        render threads (default: all cores)
  --glint PATH       the glint binary (default: \$GLINT or $ROOT/build/glint)
  -h, --help         this message

environment: GLINT (binary), TIME, REF_SPP, GLINT_MAP_CACHE (default
$ROOT/normalmaps/cache).

outputs in <outdir>: reference.exr (the halves' mean; reference-a/b.exr, reference.key,
reference-a/b.log), <technique>-on.exr,
<technique>-off.exr (+ .png, .log), compare.json, crop-<i>.png (ref | on | off),
overview.png (full frames with the crop rectangles), summary.md, summary.json.
EOF
}


# ---------------------------------------------------------------- arguments
GLINT_BIN=${GLINT:-$ROOT/build/glint}
T=${TIME:-60}
REF_SPP_N=${REF_SPP:-8192}
REF_FILE=""
REF_HALVES=""
FORCE_REF=0
SEED=1
REF_SEED=1000003
OUTDIR=""
ZOOM=4
EXPOSURE=0
THREADS=""
RES=""
SCENE=""
DEFINES=()
CROPS=()

while [[ $# -gt 0 ]]; do
  case $1 in
    -D) need_arg "$@"; DEFINES+=("$2"); shift 2 ;;
    -D*) DEFINES+=("${1#-D}"); shift ;;
    --res) need_arg "$@"; RES=$2; shift 2 ;;
    --technique) need_arg "$@"; TECH=$2; shift 2 ;;
    --time) need_arg "$@"; T=$2; shift 2 ;;
    --ref-spp) need_arg "$@"; REF_SPP_N=$2; shift 2 ;;
    --ref) need_arg "$@"; REF_FILE=$2; shift 2 ;;
    --ref-halves) need_arg "$@"; REF_HALVES=$2; shift 2 ;;
    --force-ref) FORCE_REF=1; shift ;;
    --seed) need_arg "$@"; SEED=$2; shift 2 ;;
    --ref-seed) need_arg "$@"; REF_SEED=$2; shift 2 ;;
    --out) need_arg "$@"; OUTDIR=$2; shift 2 ;;
    --crop) need_arg "$@"; CROPS+=("$2"); shift 2 ;;
    --zoom) need_arg "$@"; ZOOM=$2; shift 2 ;;
    --exposure) need_arg "$@"; EXPOSURE=$2; shift 2 ;;
    --threads) need_arg "$@"; THREADS=$2; shift 2 ;;
    --glint) need_arg "$@"; GLINT_BIN=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    -*) die "unknown option '$1' (see $PROG --help)" ;;
    *) [[ -z $SCENE ]] || die "more than one scene given ('$SCENE', '$1')"; SCENE=$1; shift ;;
  esac
done

case ${TECH:=glints} in
  glints) REF_STATE=off ;;
  snee) REF_STATE=on ;;
  *) die "--technique: expected glints or snee, got '$TECH'" ;;
esac
[[ -n $SCENE ]] || die "no scene file given (usage: $PROG [options] SCENE.xml; see --help)"
[[ -f $SCENE ]] || die "scene file not found: $SCENE"
[[ -x $GLINT_BIN ]] || die "glint binary not found or not executable: $GLINT_BIN (build it, or set GLINT=... / --glint PATH)"
command -v oiiotool >/dev/null || die "oiiotool not found in PATH (needed for the PNG crops; apt-get install openimageio-tools)"
command -v python3 >/dev/null || die "python3 not found in PATH (needed to read glint compare --json)"

is_uint() { [[ $1 =~ ^[0-9]+$ ]]; }
is_num() { [[ $1 =~ ^[0-9]*\.?[0-9]+([eE][-+]?[0-9]+)?$ ]]; }
is_num "$T" || die "--time: expected a positive number of seconds, got '$T'"
is_uint "$REF_SPP_N" && (( REF_SPP_N >= 2 )) || die "--ref-spp: expected an integer >= 2 (two halves), got '$REF_SPP_N'"
is_uint "$SEED" || die "--seed: expected a non-negative integer, got '$SEED'"
is_uint "$REF_SEED" || die "--ref-seed: expected a non-negative integer, got '$REF_SEED'"
[[ $SEED != "$REF_SEED" && $SEED != $((REF_SEED + 1)) ]] ||
  die "the reference's seeds ($REF_SEED, $((REF_SEED + 1))) must differ from the test seed ($SEED)"
is_uint "$ZOOM" && (( ZOOM > 0 )) || die "--zoom: expected a positive integer, got '$ZOOM'"
[[ $EXPOSURE =~ ^-?[0-9]*\.?[0-9]+$ ]] || die "--exposure: expected a number of stops, got '$EXPOSURE'"
[[ -z $THREADS ]] || { is_uint "$THREADS" && (( THREADS > 0 )); } || die "--threads: expected a positive integer, got '$THREADS'"
if [[ -n $RES ]]; then
  is_uint "$RES" && (( RES > 0 )) || die "--res: expected a positive integer, got '$RES'"
  DEFINES+=("res=$RES")
fi
for d in "${DEFINES[@]+"${DEFINES[@]}"}"; do
  [[ $d =~ ^[A-Za-z_][A-Za-z0-9_]*=.*$ ]] || die "-D: expected NAME=VALUE, got '$d'"
done
(( ${#CROPS[@]} <= 3 )) || die "at most 3 --crop rectangles (got ${#CROPS[@]})"
for c in "${CROPS[@]+"${CROPS[@]}"}"; do
  [[ $c =~ ^[0-9]+,[0-9]+,[0-9]+,[0-9]+$ ]] || die "--crop: expected X,Y,W,H (non-negative integers), got '$c'"
done
abs_path() { echo "$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"; }
if [[ -n $REF_FILE ]]; then
  [[ -f $REF_FILE ]] || die "reference file not found: $REF_FILE"
  [[ -z $REF_HALVES ]] || die "give either --ref or --ref-halves, not both"
  REF_FILE=$(abs_path "$REF_FILE")
fi
REF_A="" REF_B=""
if [[ -n $REF_HALVES ]]; then
  [[ $REF_HALVES =~ ^([^,]+),([^,]+)$ ]] || die "--ref-halves: expected A.exr,B.exr, got '$REF_HALVES'"
  REF_A=${BASH_REMATCH[1]} REF_B=${BASH_REMATCH[2]}
  for f in "$REF_A" "$REF_B"; do [[ -f $f ]] || die "reference half not found: $f"; done
  REF_A=$(abs_path "$REF_A") REF_B=$(abs_path "$REF_B")
fi

SCENE_ABS=$(cd "$(dirname "$SCENE")" && pwd)/$(basename "$SCENE")
STEM=$(basename "$SCENE" .xml)
[[ -n $OUTDIR ]] || OUTDIR=$ROOT/out/equal-time/$STEM
mkdir -p "$OUTDIR"
OUTDIR=$(cd "$OUTDIR" && pwd)
export GLINT_MAP_CACHE=${GLINT_MAP_CACHE:-$ROOT/normalmaps/cache}

# -D arguments in a canonical (sorted) order: the same defines always give the same key.
DARGS=()
SORTED_DEFINES=""
if (( ${#DEFINES[@]} > 0 )); then
  SORTED_DEFINES=$(printf '%s\n' "${DEFINES[@]}" | LC_ALL=C sort -u | paste -sd' ' -)
  while IFS= read -r d; do DARGS+=(-D "$d"); done < <(printf '%s\n' "${DEFINES[@]}" | LC_ALL=C sort -u)
fi
COMMON=(--no-png)
[[ -z $THREADS ]] || COMMON+=(--threads "$THREADS")

# ---------------------------------------------------------------- helpers
# render LABEL OUT.exr ARGS... : runs glint render, keeps stderr in OUT.log, and sets
# R_W R_H R_SPP R_SECS R_MEM from the summary line.
render() {
  local label=$1 out=$2; shift 2
  local log=${out%.exr}.log
  unset "INFO_CACHE[$out]"
  note "$label: $GLINT_BIN render $SCENE_ABS $* -o $out"
  if ! "$GLINT_BIN" render "$SCENE_ABS" "$@" -o "$out" 2>&1 | tee "$log" >&2; then
    die "$label render failed (log: $log)"
  fi
  local line
  line=$(tr '\r' '\n' < "$log" | grep -E '^glint: wrote ' | tail -n 1) ||
    die "$label: no 'glint: wrote ...' summary line in $log"
  # glint: wrote F: WxH, N spp in S s (X Msamples/s, Y Mrays/s), peak memory M MiB
  local re='([0-9]+)x([0-9]+), ([0-9]+) spp in ([0-9.]+) s \(([0-9.]+) Msamples/s.*peak memory ([0-9.]+) MiB'
  [[ $line =~ $re ]] || die "$label: cannot parse the summary line: $line"
  R_W=${BASH_REMATCH[1]} R_H=${BASH_REMATCH[2]} R_SPP=${BASH_REMATCH[3]}
  R_SECS=${BASH_REMATCH[4]} R_MEM=${BASH_REMATCH[6]}
}

# exr_attr FILE NAME: the value of a string/int attribute from oiiotool --info -v ("" if
# absent). oiiotool takes ~0.5 s a call: load_info FILE (in the main shell, not in $(...))
# keeps a file's header for the following exr_attr calls; render() forgets it.
declare -A INFO_CACHE=()
load_info() { INFO_CACHE[$1]=$(oiiotool --info -v "$1" 2>/dev/null || true); }
exr_attr() {
  local info
  if [[ -n ${INFO_CACHE[$1]+set} ]]; then info=${INFO_CACHE[$1]}
  else info=$(oiiotool --info -v "$1" 2>/dev/null || true); fi
  awk -v k="$2" '{ sub(/^[ \t]+/, "") } !done && index($0, k ": ") == 1 {
      v = substr($0, length(k) + 3); gsub(/^"|"$/, "", v); print v; done = 1 }' <<<"$info"
}

# ---------------------------------------------------------------- (a) reference
HALF_SPP=$((REF_SPP_N / 2))
# half_metadata_matches FILE SEED: its glint:* header says scene, defines, glints off, the
# half's spp and SEED, uninterrupted, whole film
half_metadata_matches() {
  local d
  d=$(exr_attr "$1" glint:defines | tr ' ' '\n' | sed '/^$/d' | LC_ALL=C sort -u | paste -sd' ' -)
  [[ $(exr_attr "$1" glint:scene) == "$SCENE_ABS" && $d == "$SORTED_DEFINES" &&
     $(exr_attr "$1" glint:$TECH) == "$REF_STATE" && $(exr_attr "$1" glint:spp) == "$HALF_SPP" &&
     $(exr_attr "$1" glint:seed) == "$2" && -z $(exr_attr "$1" glint:interrupted) &&
     -z $(exr_attr "$1" glint:crop) ]]
}
SCENE_SHA=$(sha256sum "$SCENE_ABS" | cut -d' ' -f1)
KEY="scene=$SCENE_ABS
scene_sha256=$SCENE_SHA
defines=$SORTED_DEFINES
$TECH=$REF_STATE
halves=2
spp=$HALF_SPP
seeds=$REF_SEED $((REF_SEED + 1))"

REF_W="" REF_H=""
REF=$OUTDIR/reference.exr
if [[ -n $REF_FILE ]]; then
  REF=$REF_FILE
  load_info "$REF"
  note "(a) reference: using $REF (given with --ref; not re-rendered, no noise correction)"
  g=$(exr_attr "$REF" glint:$TECH); d=$(exr_attr "$REF" glint:defines); s=$(exr_attr "$REF" glint:seed)
  [[ -z $g || $g == "$REF_STATE" ]] || note "warning: $REF has glint:$TECH=$g, not $REF_STATE"
  if [[ -n $d || -n $SORTED_DEFINES ]]; then
    dd=$(tr ' ' '\n' <<<"$d" | sed '/^$/d' | LC_ALL=C sort -u | paste -sd' ' -)
    [[ $dd == "$SORTED_DEFINES" ]] || note "warning: $REF was rendered with defines '$d', these renders use '$SORTED_DEFINES'"
  fi
  [[ $s != "$SEED" ]] || die "the reference $REF has seed $s, the same as the test renders (use --seed)"
else
  if [[ -n $REF_A ]]; then
    note "(a) reference: the mean of $REF_A and $REF_B (given with --ref-halves; not re-rendered)"
    for f in "$REF_A" "$REF_B"; do
      [[ $(exr_attr "$f" glint:seed) != "$SEED" ]] || die "the reference half $f has the test renders' seed $SEED (use --seed)"
    done
  else
    REF_A=$OUTDIR/reference-a.exr REF_B=$OUTDIR/reference-b.exr
    if [[ $FORCE_REF == 0 && -f $REF_A && -f $REF_B && -f $REF && -f $OUTDIR/reference.key ]] &&
       [[ $(cat "$OUTDIR/reference.key") == "$KEY" ]]; then
      note "(a) reference: reusing $REF_A and $REF_B (reference.key matches: same scene file, defines, spp, seeds)"
    elif [[ $FORCE_REF == 0 && -f $REF_A && -f $REF_B && ! -f $OUTDIR/reference.key ]] &&
         half_metadata_matches "$REF_A" "$REF_SEED" && half_metadata_matches "$REF_B" $((REF_SEED + 1)); then
      # no sidecar (e.g. copied from another machine): the EXRs' glint:* headers decide
      note "(a) reference: reusing $REF_A and $REF_B (no reference.key, but their glint:* metadata match; the scene file's contents are not checked)"
      printf '%s\n' "$KEY" > "$OUTDIR/reference.key"
    else
      [[ ! -f $REF_A && ! -f $REF_B ]] || note "(a) reference: the halves in $OUTDIR do not match this run (or --force-ref): re-rendering"
      rm -f "$OUTDIR/reference.key"
      for half in a b; do
        seed=$REF_SEED f=$REF_A
        [[ $half == a ]] || { seed=$((REF_SEED + 1)); f=$REF_B; }
        note "(a) reference, half $half: --$TECH $REF_STATE at $HALF_SPP spp, seed $seed (the long step)"
        render "reference half $half" "$f" "${DARGS[@]+"${DARGS[@]}"}" --"$TECH" "$REF_STATE" --spp "$HALF_SPP" --seed "$seed" "${COMMON[@]}"
        note "(a) reference, half $half: ${R_W}x${R_H}, $R_SPP spp in $R_SECS s"
      done
      printf '%s\n' "$KEY" > "$OUTDIR/reference.key"
    fi
  fi
  # the reference image itself (crops, previews): the halves' spp-weighted mean
  "$GLINT_BIN" merge "$REF_A" "$REF_B" -o "$REF" --no-png >/dev/null ||
    die "glint merge of the reference halves failed (see above)"
  unset "INFO_CACHE[$REF]"
fi
[[ -n ${INFO_CACHE[$REF]+set} ]] || load_info "$REF"
f=$(exr_attr "$REF" glint:film)
if [[ $f =~ ^([0-9]+)\ ([0-9]+)$ ]]; then REF_W=${BASH_REMATCH[1]} REF_H=${BASH_REMATCH[2]}; fi
[[ -z $(exr_attr "$REF" glint:crop) ]] || note "warning: the reference $REF is a crop (glint:crop); compare needs equal sizes"

# crop rectangles: checked against the reference's film now, before the test renders
check_crops() {  # W H
  local c cx cy cw ch
  for c in "${CROPS[@]+"${CROPS[@]}"}"; do
    IFS=, read -r cx cy cw ch <<<"$c"
    (( cw > 0 && ch > 0 && cx + cw <= $1 && cy + ch <= $2 )) ||
      die "--crop $c lies outside the ${1}x${2} frame (or is empty)"
  done
}
[[ -z $REF_W ]] || check_crops "$REF_W" "$REF_H"

# ---------------------------------------------------------------- (b), (c) equal-time renders
ON=$OUTDIR/$TECH-on.exr
OFF=$OUTDIR/$TECH-off.exr
note "(b) $TECH on, --time $T s"
render "$TECH on" "$ON" "${DARGS[@]+"${DARGS[@]}"}" --"$TECH" on --time "$T" --seed "$SEED" "${COMMON[@]}"
W=$R_W H=$R_H SPP_ON=$R_SPP SECS_ON=$R_SECS MEM_ON=$R_MEM
note "(c) $TECH off, --time $T s"
render "$TECH off" "$OFF" "${DARGS[@]+"${DARGS[@]}"}" --"$TECH" off --time "$T" --seed "$SEED" "${COMMON[@]}"
SPP_OFF=$R_SPP SECS_OFF=$R_SECS MEM_OFF=$R_MEM
[[ -z $REF_W || ( $REF_W == "$W" && $REF_H == "$H" ) ]] ||
  die "the reference is ${REF_W}x${REF_H}, the test renders ${W}x${H} (different --res / film?)"

# sRGB previews with the common exposure (glint's own PNGs are skipped with --no-png)
for img in "$REF" "$ON" "$OFF"; do
  base=$(basename "${img%.exr}")
  oiiotool "$img" --ch R,G,B --mulc "$(awk -v e="$EXPOSURE" 'BEGIN { printf "%.9g", 2^e }')" \
    --colorconvert linear sRGB -d uint8 -o "$OUTDIR/$base.png"
done

# ---------------------------------------------------------------- (d) errors
REF_ARGS=(--ref "$REF")
[[ -z $REF_A ]] || REF_ARGS=(--ref-halves "$REF_A" "$REF_B")
note "(d) $GLINT_BIN compare ${REF_ARGS[*]} $ON $OFF --json"
"$GLINT_BIN" compare "${REF_ARGS[@]}" "$ON" "$OFF" --json > "$OUTDIR/compare.json" ||
  die "glint compare failed (see above)"
# RMSE relMSE, corrected RMSE relMSE (— without halves) of on, then off; the reference's noise
read -r RMSE_ON REL_ON CRMSE_ON CREL_ON RMSE_OFF REL_OFF CRMSE_OFF CREL_OFF REF_NOISE < <(python3 - "$OUTDIR/compare.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
imgs = d["images"]
assert len(imgs) == 2, "expected two images in compare.json"
fmt = lambda v: "-" if v is None else "%.6g" % v
vals = []
for im in imgs:
    o = im["overall"]
    vals += [o["rmse"], o["rel_mse"], o.get("rmse_corrected"), o.get("rel_mse_corrected")]
vals.append(imgs[0]["overall"].get("ref_noise_rms"))
print(" ".join(fmt(v) for v in vals))
PY
) || true
[[ -n ${REF_NOISE:-} ]] || die "could not read the errors from $OUTDIR/compare.json"
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (a == "-" || b == "-") print "-"; else if (b > 0) printf "%.3g", a / b; else print "inf" }'; }
RMSE_RATIO=$(ratio "$RMSE_OFF" "$RMSE_ON")
REL_RATIO=$(ratio "$REL_OFF" "$REL_ON")
CRMSE_RATIO=$(ratio "$CRMSE_OFF" "$CRMSE_ON")
CREL_RATIO=$(ratio "$CREL_OFF" "$CREL_ON")

# ---------------------------------------------------------------- (e) crops
if (( ${#CROPS[@]} == 0 )); then
  cw=$(( W / 4 > 0 ? W / 4 : 1 )); ch=$(( H / 4 > 0 ? H / 4 : 1 ))
  CROPS=("$(( (W - cw) / 2 )),$(( (H - ch) / 2 )),$cw,$ch")
fi
GAIN=$(awk -v e="$EXPOSURE" 'BEGIN { printf "%.9g", 2^e }')
check_crops "$W" "$H"
rm -f "$OUTDIR"/crop-[0-9].png
CROP_PNGS=()
BOXES=()
i=0
for c in "${CROPS[@]}"; do
  i=$((i + 1))
  IFS=, read -r cx cy cw ch <<<"$c"
  geom="${cw}x${ch}+${cx}+${cy}"
  big="$((cw * ZOOM))x$((ch * ZOOM))"
  png=$OUTDIR/crop-$i.png
  args=()
  for img in "$REF" "$ON" "$OFF"; do
    args+=("$img" --ch R,G,B --cut "$geom" --resample:interp=0 "$big")
  done
  oiiotool "${args[@]}" --mosaic:pad=$(( ZOOM > 2 ? ZOOM : 2 )) 3x1 --mulc "$GAIN" \
    --colorconvert linear sRGB -d uint8 -o "$png"
  CROP_PNGS+=("$png")
  BOXES+=(--box:color=1,0.2,0.2 "$cx,$cy,$((cx + cw - 1)),$((cy + ch - 1))")
  note "(e) crop $i ($geom, ${ZOOM}x): $png  [reference | $TECH on | $TECH off]"
done
# overview: the three full frames side by side, crop rectangles marked in red
oview=()
for img in "$REF" "$ON" "$OFF"; do
  oview+=("$img" --ch R,G,B --mulc "$GAIN" "${BOXES[@]}")
done
oiiotool "${oview[@]}" --mosaic:pad=4 3x1 --colorconvert linear sRGB -d uint8 -o "$OUTDIR/overview.png"

# ---------------------------------------------------------------- (f) summary
REF_SPP_SHOWN=$(exr_attr "$REF" glint:spp)
DEF_SHOWN=${SORTED_DEFINES:-—}
HEADER="| scene | defines | film | T (s) | spp on | spp off | RMSE on | RMSE off | RMSE off/on | relMSE on | relMSE off | relMSE off/on | RMSE corr. on | RMSE corr. off | off/on | relMSE corr. on | relMSE corr. off | off/on | reference (its noise) |
|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
ROW="| $STEM | \`$DEF_SHOWN\` | ${W}×${H} | $T | $SPP_ON | $SPP_OFF | $RMSE_ON | $RMSE_OFF | $RMSE_RATIO | $REL_ON | $REL_OFF | $REL_RATIO | $CRMSE_ON | $CRMSE_OFF | $CRMSE_RATIO | $CREL_ON | $CREL_OFF | $CREL_RATIO | ${REF_SPP_SHOWN:-?} spp, --$TECH $REF_STATE ($REF_NOISE) |"
{
  echo "$HEADER"
  echo "$ROW"
  echo
  echo "Render times (s): $TECH on $SECS_ON, $TECH off $SECS_OFF; peak memory (MiB): on $MEM_ON, off $MEM_OFF."
  echo "Ratios > 1: $TECH on has the lower error at equal time. \"corr.\": the squared errors less the reference's own noise (its two halves' (A-B)^2/4; image_compare.h), - without halves."
  echo "Crops (reference | $TECH on | $TECH off, exposure $EXPOSURE):"
  for p in "${CROP_PNGS[@]}"; do echo "![]($(basename "$p"))"; done
} > "$OUTDIR/summary.md"
cat > "$OUTDIR/summary.json" <<EOF
{"scene": "$STEM", "defines": "$SORTED_DEFINES", "width": $W, "height": $H, "time_budget": $T,
 "on": {"spp": $SPP_ON, "seconds": $SECS_ON, "rmse": $RMSE_ON, "rel_mse": $REL_ON, "rmse_corrected": "$CRMSE_ON", "rel_mse_corrected": "$CREL_ON"},
 "off": {"spp": $SPP_OFF, "seconds": $SECS_OFF, "rmse": $RMSE_OFF, "rel_mse": $REL_OFF, "rmse_corrected": "$CRMSE_OFF", "rel_mse_corrected": "$CREL_OFF"},
 "reference_noise_rms": "$REF_NOISE",
 "rmse_ratio_off_on": "$RMSE_RATIO", "rel_mse_ratio_off_on": "$REL_RATIO",
 "rmse_corrected_ratio_off_on": "$CRMSE_RATIO", "rel_mse_corrected_ratio_off_on": "$CREL_RATIO"}
EOF
note "(f) wrote $OUTDIR/summary.md"
echo "$HEADER"
echo "$ROW"
