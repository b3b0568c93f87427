#!/usr/bin/env bash
# setup.sh — installs every Debian package graspd needs (idempotent), then configures and
# builds the project with CMake into build/ (Release by default).
#
#   ./setup.sh                 install missing packages, configure, build
#   BUILD_TYPE=Debug ./setup.sh
#   SKIP_APT=1 ./setup.sh      build only (packages already present)
#   SETUP_PROFILE=image ./setup.sh
#                              what the container image's build stage runs (docker/Dockerfile):
#                              the build packages only (no Chromium, Redis, clang, NumPy) and the
#                              programs only (no tests, benchmarks or sanitizer sub-build)
#
# Runs as root on a fresh Debian bookworm machine (uses sudo when not root).
set -euo pipefail
cd "$(dirname "$0")"

# What each package is for: compilers and build tools; Eigen (all geometry); PCL (the SHOT,
# Spin Image and FPFH baselines; its CMake config needs MPI's C target, hence libopenmpi-dev);
# nanoflann (k-nearest neighbours for normals); libsvm (the grasp classifier); CLI11 (command
# line); for physics/: assimp (Collada, STL, OBJ, PLY meshes), tinyxml2 (Gazebo model.sdf),
# Bullet and its extras (HACD convex decomposition); nlohmann-json (JSON records and the
# protocol); GoogleTest; for the server: standalone Asio (sockets), spdlog (logs), SQLite (the
# store); Python 3 with NumPy (the Python client and its tests) and venv (the
# client pip-installed offline into a fresh environment); redis-server and redis-tools
# (redis-benchmark, the baseline of the server benchmark); for the experiment's report: npm
# (CMake fetches three.js with it), Chromium and a font (PNG plots, the report page's test);
# clang with its sanitizer and libFuzzer runtimes and LLVM's OpenMP (the sanitizer suite,
# tests/fuzz, a clang sub-build in build/sanitize); Slurm's controller, node daemon and client
# with munge (tests/slurm starts a private single-machine cluster; without a slurm.conf in
# /etc/slurm the packages' own services stay stopped); PyYAML (tests/k8s reads the manifests).
BUILD_PACKAGES=(
  build-essential cmake ninja-build
  libeigen3-dev libpcl-dev libopenmpi-dev libnanoflann-dev libcli11-dev
  libassimp-dev libtinyxml2-dev libbullet-dev libbullet-extras-dev
  libgtest-dev nlohmann-json3-dev
  libsvm-dev libasio-dev libspdlog-dev libsqlite3-dev
)
TEST_PACKAGES=(
  python3 python3-numpy python3-venv redis-server redis-tools
  chromium fonts-dejavu-core
  clang libclang-rt-14-dev libomp-dev
  slurmctld slurmd slurm-client munge python3-yaml
)
# graspd_engine, the descriptor engine as a Python module (core/python); not in the image,
# which has no Python.
MODULE_PACKAGES=(python3-dev pybind11-dev)
CMAKE_ARGS=()
case "${SETUP_PROFILE:-full}" in
  full) PACKAGES=("${BUILD_PACKAGES[@]}" "${MODULE_PACKAGES[@]}" "${TEST_PACKAGES[@]}") ;;
  image)
    PACKAGES=("${BUILD_PACKAGES[@]}")
    CMAKE_ARGS=(-DGRASPD_BUILD_TESTS=OFF -DGRASPD_BUILD_BENCHMARKS=OFF -DGRASPD_PYTHON_MODULE=OFF)
    ;;
  *) echo "setup.sh: SETUP_PROFILE is full or image, not '${SETUP_PROFILE}'" >&2; exit 2 ;;
esac

if [ "${SKIP_APT:-0}" != 1 ]; then
  missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  # Any npm will do (Debian's, or one that came with a Node.js from elsewhere).
  command -v npm >/dev/null || missing+=(npm)
  if [ ${#missing[@]} -gt 0 ]; then
    SUDO=""; [ "$(id -u)" = 0 ] || SUDO=sudo
    echo "setup.sh: installing ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    $SUDO apt-get update -qq
    $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  fi
fi

# -Werror on graspd's own code: this is the toolchain the code is kept warning-free on.
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" -DGRASPD_WERROR=ON \
  "${CMAKE_ARGS[@]}" >/dev/null
cmake --build build --parallel "$(nproc)"
