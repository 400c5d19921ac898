#!/usr/bin/env bash
# tools/image-hashes.sh — one hash of the rendered pixels per shipped scene, to show that a
# change which should not alter images does not: run it on two builds and diff the output.
#
#   bash tools/image-hashes.sh [glint executable (default build/glint)] [spp (default 4)]
#
# Every scene in scenes/ is rendered at a fixed seed and spp with glints on, with
# --glints off, with --direct light, --direct bsdf and --mis balance; the hash is OpenImageIO's SHA-1 of the pixel data (iinfo --hash), so
# metadata such as the render time does not enter it.
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."
glint=$(realpath "${1:-build/glint}")
spp=${2:-4}
command -v iinfo >/dev/null || { echo "image-hashes: iinfo (openimageio-tools) not found" >&2; exit 1; }
[[ -x "$glint" ]] || { echo "image-hashes: $glint is not an executable" >&2; exit 1; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

hash_of() {  # scene, label, extra render arguments...
  local scene=$1 label=$2
  shift 2
  "$glint" render "$scene" --spp "$spp" --seed 7 --threads 2 -q --no-png -o "$tmp/img.exr" "$@" >/dev/null 2>&1
  printf '%-32s %-14s %s\n' "$(basename "$scene")" "$label" \
    "$(iinfo --hash "$tmp/img.exr" | sed -n 's/.*SHA-1: *\([0-9A-Fa-f]*\).*/\1/p')"
}

for scene in scenes/*.xml; do
  hash_of "$scene" glints
  hash_of "$scene" glints-off --glints off
  hash_of "$scene" direct-light --direct light
  hash_of "$scene" direct-bsdf --direct bsdf
  hash_of "$scene" mis-balance --mis balance
done
