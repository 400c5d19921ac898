#!/usr/bin/env bash
# bench/glint_grid.sh — glints against plain normal mapping (`--glints off`) at equal time over
# a grid of regimes on bench/scenes/glint-plate.xml (by default the real brushed-copper map):
# material × light × α × footprint size. See bench/README.md.
#
#   bench/glint_grid.sh [options]
#
# Every render of a cell gets the same time budget (--time), glints and plain alike, for
# --seeds seeds; a mode's noise is the RMS difference of two seeds' images / √2, combined in
# squares over all seed pairs, and the cell's equal-time ratio is (noise · √time) of plain
# over that of glints: above 1, glints have less noise at equal time. Both estimate the same
# image (the tests check that glints converge to --glints off), so the seed-to-seed noise is
# the error that remains. Plain's relative noise (noise / image mean) says where plain is
# noisy: the goal is a ratio ≥ 10 where it is above 0.3, and ≥ 1 everywhere.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
PROG=$(basename "$0")
# shellcheck source=bench/common.sh
source "$ROOT/bench/common.sh"

usage() {
  cat <<EOF
usage: $PROG [options]

options:
  --glint PATH       the glint binary (default: \$GLINT or $ROOT/build/glint)
  --map SPEC         the normal map (a file or a generator spec; default: the brushed copper map)
  --materials LIST   comma-separated conductor,dielectric (default both)
  --lights LIST      comma-separated sphere-light angular radii in radians, or env for the
                     environment map (scenes/textures/sky.exr, its sun in the specular
                     direction); default 0.002,0.02,0.2,env
  --alphas LIST      comma-separated GGX roughnesses (default 0,0.005,0.02,0.1)
  --texels LIST      comma-separated footprint sizes: mean texels per pixel (area) over the
                     plate, set by the map's tiling (default 0.5,4,32,1000)
  --time SECONDS     render time of every render (default 1.5)
  --seeds N          seeds per cell and mode, ≥ 2 (default 2)
  --res N            film resolution (default 256)
  --out DIR          output directory (default: out/glint-grid)
  --smoke            a 64² film, 2 seeds, 0.3 s, two cells: checks the script, measures nothing
  -h, --help         this message

The plate covers ~49,200 pixels of a 256² film, so a W × H map at tiling t gives
W H t² / 49,200 texels per pixel (the script scales the pixel count with --res).
Outputs: <out>/grid.md (the table), <out>/grid.tsv (the same, tab-separated), the images and
logs of every render.
EOF
}

GLINT_BIN=${GLINT:-$ROOT/build/glint}
MAP=""
MATERIALS=conductor,dielectric
LIGHTS=0.002,0.02,0.2,env
ALPHAS=0,0.005,0.02,0.1
TEXELS=0.5,4,32,1000
TIME=1.5
SEEDS=2
RES=256
OUT=out/glint-grid
SMOKE=0
while [[ $# -gt 0 ]]; do
  case $1 in
    --glint) need_arg "$@"; GLINT_BIN=$2; shift 2 ;;
    --map) need_arg "$@"; MAP=$2; shift 2 ;;
    --materials) need_arg "$@"; MATERIALS=$2; shift 2 ;;
    --lights) need_arg "$@"; LIGHTS=$2; shift 2 ;;
    --alphas) need_arg "$@"; ALPHAS=$2; shift 2 ;;
    --texels) need_arg "$@"; TEXELS=$2; shift 2 ;;
    --time) need_arg "$@"; TIME=$2; shift 2 ;;
    --seeds) need_arg "$@"; SEEDS=$2; shift 2 ;;
    --res) need_arg "$@"; RES=$2; shift 2 ;;
    --out) need_arg "$@"; OUT=$2; shift 2 ;;
    --smoke) SMOKE=1; shift ;;
    -h | --help) usage; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
if ((SMOKE)); then
  SEEDS=2 RES=64 TIME=0.3 MATERIALS=conductor LIGHTS=0.02,0.2 ALPHAS=0.02 TEXELS=4
fi
[[ -x $GLINT_BIN ]] || die "glint binary not found or not executable: $GLINT_BIN"
[[ $SEEDS =~ ^[0-9]+$ && $SEEDS -ge 2 ]] || die "--seeds: expected an integer ≥ 2, got '$SEEDS'"
[[ $RES =~ ^[0-9]+$ && $RES -ge 8 ]] || die "--res: expected an integer ≥ 8, got '$RES'"
python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) > 0 else 1)" "$TIME" 2>/dev/null ||
  die "--time: expected a positive number of seconds, got '$TIME'"
SCENE=$ROOT/bench/scenes/glint-plate.xml
mkdir -p "$OUT"

# The map's size: a generator spec's (kind:size[:...]) or the file's (oiiotool --info).
map_spec=${MAP:-$ROOT/tests/data/normalmaps/copper_brushed_normal.png}
MAP_W="" MAP_H=""
if [[ -f $map_spec ]]; then
  command -v oiiotool >/dev/null || die "oiiotool is needed to read the size of $map_spec"
  read -r MAP_W MAP_H < <(oiiotool --info "$map_spec" | grep -oE '[0-9]+ x +[0-9]+' | head -n 1 | tr -d 'x') || true
elif [[ $map_spec =~ ^[a-z]+:([0-9]+) ]]; then
  MAP_W=${BASH_REMATCH[1]} MAP_H=${BASH_REMATCH[1]}
else
  die "--map: neither a file nor a generator spec (kind:size[:...]): '$map_spec'"
fi
[[ $MAP_W =~ ^[0-9]+$ && $MAP_H =~ ^[0-9]+$ ]] || die "could not read the size of $map_spec"

# cell_args MATERIAL LIGHT ALPHA TEXELS: the -D values of the cell's renders, one per line
cell_args() {
  python3 - "$@" "$MAP_W" "$MAP_H" "$RES" <<'PY'
import math, sys
material, light, alpha, texels, w, h, res = sys.argv[1:]
# the plate's pixels at this resolution (49,208 at 256²); texels per pixel = W H t² / pixels
pixels = 49208.0 * (float(res) / 256.0) ** 2
tiling = math.sqrt(float(texels) * pixels / (float(w) * float(h)))
args = [f"material={material}", f"alpha={alpha}", f"tiling={tiling:.6g}"]
if light == "env":
    args.append("light=env")
else:
    # a sphere 3.5355 from the plate's centre, of angular radius `light`; its radiance keeps
    # the flux of the scene's default light (radius 0.064, radiance 2000)
    radius = 3.5355 * math.sin(float(light))
    args += ["light=sphere", f"light_radius={radius:.6g}", f"light_radiance={2000.0 * (0.064 / radius) ** 2:.6g}"]
print("\n".join(args))
PY
}

# render MODE NAME SEED VALUES...: prints "<spp> spp in <seconds> s"
render() {
  local mode=$1 name=$2 seed=$3
  shift 3
  local out="$OUT/$name-$mode-$seed" args=(-D "res=$RES" --time "$TIME" --seed "$seed" --no-png) d
  for d in "$@"; do args+=(-D "$d"); done
  [[ -n $MAP ]] && args+=(-D "map=$MAP")
  [[ $mode == plain ]] && args+=(--glints off)
  "$GLINT_BIN" render "$SCENE" "${args[@]}" -o "$out.exr" >"$out.log" 2>&1 || die "render failed (log: $out.log)"
  grep -oE '[0-9]+ spp in [0-9.]+ s' "$out.log" | head -n 1
}

# noise MODE NAME: the seed-pair RMS differences / √2 combined in squares, and the images' mean
noise() {
  local mode=$1 name=$2 i j
  for ((i = 1; i <= SEEDS; ++i)); do
    for ((j = i + 1; j <= SEEDS; ++j)); do
      "$GLINT_BIN" compare "$OUT/$name-$mode-$i.exr" "$OUT/$name-$mode-$j.exr" --json
    done
  done | python3 -c '
import json, sys
text, pos, dec, sq, means = sys.stdin.read(), 0, json.JSONDecoder(), [], []
while text[pos:].strip():
    while text[pos].isspace(): pos += 1
    doc, pos = dec.raw_decode(text, pos)
    o = doc["images"][0]["overall"]
    sq.append(o["rmse"] ** 2 / 2)
    means += [o["mean"], o["mean_ref"]]
print((sum(sq) / len(sq)) ** 0.5, sum(means) / len(means))'
}

TABLE="$OUT/grid.md" TSV="$OUT/grid.tsv"
{
  echo "| material | light | α | texels/px | glints: spp, noise | plain: spp, noise, relative | equal-time ratio |"
  echo "|---|---|---|---|---|---|---|"
} >"$TABLE"
printf 'material\tlight\talpha\ttexels\tglint_spp\tglint_time\tglint_noise\tplain_spp\tplain_time\tplain_noise\tplain_relative\tratio\n' >"$TSV"
IFS=, read -r -a materials <<<"$MATERIALS"
IFS=, read -r -a lights <<<"$LIGHTS"
IFS=, read -r -a alphas <<<"$ALPHAS"
IFS=, read -r -a texels <<<"$TEXELS"
for m in "${materials[@]}"; do
  [[ $m == conductor || $m == dielectric ]] || die "--materials: unknown material '$m'"
  for l in "${lights[@]}"; do
    for a in "${alphas[@]}"; do
      for tx in "${texels[@]}"; do
        name="$m-$l-a$a-t$tx"
        mapfile -t values < <(cell_args "$m" "$l" "$a" "$tx")
        declare -A spp=() secs=()
        for mode in glints plain; do
          spp_sum=0 time_sum=0
          for ((s = 1; s <= SEEDS; ++s)); do
            read -r n _ _ t _ < <(render "$mode" "$name" "$s" "${values[@]}")
            spp_sum=$((spp_sum + n)) time_sum=$(python3 -c "print($time_sum + $t)")
          done
          spp[$mode]=$((spp_sum / SEEDS)) secs[$mode]=$(python3 -c "print($time_sum / $SEEDS)")
        done
        read -r ng _ < <(noise glints "$name")
        read -r np mean < <(noise plain "$name")
        python3 - "$m" "$l" "$a" "$tx" "${spp[glints]}" "${secs[glints]}" "$ng" "${spp[plain]}" "${secs[plain]}" \
          "$np" "$mean" "$TABLE" "$TSV" <<'PY'
import math, sys
m, l, a, tx, sg, tg, ng, sp, tp, np_, mean, table, tsv = sys.argv[1:]
tg, ng, tp, np_, mean = map(float, (tg, ng, tp, np_, mean))
rel = np_ / mean if mean > 0 else float("nan")
ratio = np_ * math.sqrt(tp) / (ng * math.sqrt(tg)) if ng > 0 and tg > 0 else float("inf")
light = "environment" if l == "env" else f"{l} rad"
with open(table, "a") as f:
    f.write(f"| {m} | {light} | {a} | {tx} | {sg}, {ng:.4g} | {sp}, {np_:.4g}, {rel:.3g} | {ratio:.3g} |\n")
with open(tsv, "a") as f:
    f.write("\t".join([m, l, a, tx, sg, f"{tg:.3f}", f"{ng:.6g}", sp, f"{tp:.3f}", f"{np_:.6g}",
                       f"{rel:.4g}", f"{ratio:.4g}"]) + "\n")
PY
        note "$(tail -n 1 "$TABLE")"
      done
    done
  done
done
note "wrote $TABLE"
cat "$TABLE"
