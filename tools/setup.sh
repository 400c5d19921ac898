#!/usr/bin/env bash
# tools/setup.sh — install what glint needs on Debian 12, then configure and build Release
# into build/.
#
#   bash tools/setup.sh [extra cmake configure arguments...]
#
# Idempotent: packages already installed are not touched (no output at all when nothing
# is missing), `apt-get update` runs only when something must be installed, and an
# already configured build/ is only brought up to date. Works from any directory.
# Needs root for installing, or sudo. Environment: GLINT_JOBS (default: nproc).
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."
repo_root=$(pwd -P)

# ---- 1. Debian packages -------------------------------------------------------------
packages=(
  build-essential cmake pkg-config
  libopenimageio-dev openimageio-tools libopenexr-dev
  libembree-dev libglm-dev libtbb-dev libpugixml-dev libcli11-dev libtinyobjloader-dev libassimp-dev zlib1g-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  # Debian 12's OpenImageIO CMake package lists /usr/include/opencv4 as an include
  # directory of OpenImageIO::OpenImageIO; without it CMake's generate step fails.
  libopencv-core-dev
  # The Python module (src/python) and its tests and examples, for Debian's python3.
  python3-dev pybind11-dev python3-numpy python3-pytest python3-matplotlib
)

die() {
  echo "setup: error: $*" >&2
  exit 1
}

# shellcheck source=lib/packages.sh
source tools/lib/packages.sh
ensure_packages setup "${packages[@]}"

# ---- 2. configure + build (Release) into build/ -----------------------------------
build_dir=build
log="$build_dir/build.log"
mkdir -p "$build_dir"

# A build/ configured from another checkout (e.g. a copied tree) cannot be reused.
if [[ -f "$build_dir/CMakeCache.txt" ]]; then
  cached_src=$(sed -n 's/^CMAKE_HOME_DIRECTORY:INTERNAL=//p' "$build_dir/CMakeCache.txt")
  if [[ -n "$cached_src" && "$(cd "$cached_src" 2>/dev/null && pwd -P)" != "$repo_root" ]]; then
    echo "setup: $build_dir/ was configured for $cached_src: reconfiguring from scratch"
    rm -rf "$build_dir/CMakeCache.txt" "$build_dir/CMakeFiles"
  fi
fi

jobs=${GLINT_JOBS:-$(nproc 2>/dev/null || echo 2)}
start=$SECONDS
echo "setup: building Release into $build_dir/ with $jobs jobs (log: $log) ..."
: >"$log"
# The Python module is built for Debian's interpreter, which the packages above serve (not a
# python3 that comes first on PATH, e.g. pyenv's).
python_args=()
[[ -x /usr/bin/python3 ]] && python_args=(-DPython3_EXECUTABLE=/usr/bin/python3)
if ! cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release "${python_args[@]}" "$@" >>"$log" 2>&1; then
  show_tail "$log"
  die "cmake configure failed"
fi
if ! cmake --build "$build_dir" -j"$jobs" >>"$log" 2>&1; then
  show_tail "$log"
  die "build failed"
fi
echo "setup: build OK in $((SECONDS - start)) s ($build_dir/glint)"
