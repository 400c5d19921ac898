#!/usr/bin/env bash
# tests/fuzz/collect_seeds.sh — the fuzz targets' seed corpora, from files the repository
# already has (scenes, test data) plus the small extra seeds in tests/fuzz/seeds/:
#
#   bash tests/fuzz/collect_seeds.sh SOURCE_DIR OUT_DIR
#
# writes OUT_DIR/<entry>/ for each entry point (tests/fuzz/entry_points.h), replacing what
# was there. Images are shrunk to 16 × 16 (oiiotool, Debian openimageio-tools) in each
# format and depth the loaders take, since a fuzzer mutates small inputs far faster.
set -euo pipefail

src=$1
out=$2
rm -rf "$out"
for e in scene_parser mesh normal_map envmap generator_spec exr_metadata ndf_query; do
  mkdir -p "$out/$e"
  if [[ -d "$src/tests/fuzz/seeds/$e" ]]; then
    cp "$src/tests/fuzz/seeds/$e"/* "$out/$e/" 2>/dev/null || true
  fi
done

# Copies FILE to DIR under a name that keeps its path (a/b/c.xml -> a_b_c.xml).
copy_seed() {
  local file=$1 dir=$2
  local rel=${file#"$src"/}
  cp "$file" "$dir/${rel//\//_}"
}

# Scene files: the bundled scenes and the parser tests' files.
while IFS= read -r f; do copy_seed "$f" "$out/scene_parser"; done \
  < <(find "$src/scenes" "$src/tests/data/scenes" -name '*.xml' | sort)

# Meshes up to 64 KiB (the teapot is left out: a large seed slows every mutation).
while IFS= read -r f; do copy_seed "$f" "$out/mesh"; done \
  < <(find "$src/scenes" "$src/tests/data" \( -name '*.obj' -o -name '*.ply' \) -size -64k | sort)

# Generator specs named in the scenes and the normal-map README.
grep -rhoE '(scratches|brushed|flakes|bumps|waves|flat):[0-9]+(:[a-z]+=[0-9.e+-]+)*' \
    "$src/scenes" "$src/normalmaps/README.md" 2>/dev/null | sort -u |
  while IFS= read -r spec; do
    printf '%s' "$spec" >"$out/generator_spec/${spec//[:=]/_}"
  done

# Images: the test normal maps and the scenes' textures, 16 × 16, in every format.
if command -v oiiotool >/dev/null 2>&1; then
  while IFS= read -r f; do
    name=$(basename "${f%.*}")
    for dir in normal_map envmap; do
      oiiotool "$f" --ch R,G,B --resize 16x16 -d uint8 -o "$out/$dir/$name-8.png" \
        -d uint16 -o "$out/$dir/$name-16.png" -d uint8 -o "$out/$dir/$name.jpg" \
        -d uint16 -o "$out/$dir/$name-16.tif" -d float -o "$out/$dir/$name-float.tif" \
        -d half -o "$out/$dir/$name-half.exr" -d float -o "$out/$dir/$name-float.exr" \
        -o "$out/$dir/$name.hdr" 2>/dev/null ||
        echo "collect_seeds: warning: oiiotool could not convert $f" >&2
    done
  done < <(find "$src/tests/data/normalmaps" "$src/scenes/textures" \
             \( -name '*.png' -o -name '*.jpg' -o -name '*.exr' -o -name '*.tif' \) | sort)
else
  echo "collect_seeds: warning: no oiiotool (openimageio-tools): the image targets start from tests/fuzz/seeds/ alone" >&2
fi
