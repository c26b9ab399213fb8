#!/usr/bin/env bash
# Installs the Debian packages btftile needs (only the missing ones, so a warm
# machine pays nothing), then configures and builds into build/ (or another
# folder). Usage: scripts/bootstrap.sh [--sanitize] [--build-dir DIR] [--target T]...
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  cmake ninja-build g++ pkg-config
  libeigen3-dev libfmt-dev nlohmann-json3-dev libcli11-dev
  libopenimageio-dev openimageio-tools libopenexr-dev
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers vulkan-tools glslang-tools spirv-tools
  libglfw3-dev libglm-dev libembree-dev libtinygltf-dev libboost-graph-dev libimgui-dev
  libgtest-dev libbenchmark-dev xvfb xauth gnuplot-nox ccache
  slurm-wlm munge python3-venv
)

build_dir=build
sanitize=OFF
targets=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --sanitize) sanitize=ON; build_dir=build-asan ;;
    --build-dir) build_dir="$2"; shift ;;
    --target) targets+=("$2"); shift ;;
    *) echo "bootstrap.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [[ ${#missing[@]} -gt 0 ]]; then
  echo "bootstrap: installing ${missing[*]}"
  sudo_cmd=()
  [[ $(id -u) -eq 0 ]] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# Paths relative to the checkout, so clones in other folders share the cache.
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=true

build_type=Release
config=()
if [[ $sanitize == ON ]]; then
  # The sanitizer tree runs only the cpu tests: it leaves out the Vulkan layer
  # (btftile's GPU paths, viewer, GPU tests) and keeps line tables only (-g1,
  # enough for the sanitizers' stack traces), which halves its build time.
  build_type=RelWithDebInfo
  config=(-DBTFTILE_GPU=OFF "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG")
fi
if [[ ! -f "$build_dir/build.ninja" ]]; then
  cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=$build_type -DBTFTILE_SANITIZE=$sanitize "${config[@]}"
fi
cmake --build "$build_dir" ${targets[@]+--target "${targets[@]}"}
