#!/usr/bin/env bash
# Installs what vipro needs to build and test, from Debian 12 packages. Safe to run again: when
# every package is already installed it does nothing (no apt-get update, no network).
#   tools/install-deps.sh          everything: the program, its tests, benchmarks, fuzzing, Python
#   tools/install-deps.sh --app    only what the vipro program needs (cmake --preset app)
set -euo pipefail

app_packages=(
  g++ cmake ninja-build pkg-config     # toolchain
  libtomlplusplus-dev                  # scene files (TOML)
  libcli11-dev                         # command line
  nlohmann-json3-dev                   # metrics.json
  libbox2d-dev                         # robots (Box2D 2.4.1)
  libosmesa6-dev libpng-dev libstb-dev # off-screen rendering, PNG, stb (glyph quads, stroke font)
  libfreetype-dev                      # fonts: FreeType reads font files safely
  libcairo2-dev                        # the figures: PNG, SVG and PDF drawn by one code path
  fonts-dejavu-core                    # DejaVu Sans for the frames and figures
  ffmpeg                               # video.mp4 (and ffprobe for the tests)
  libeigen3-dev                        # spectral analysis
  libspectra-dev                       # Arnoldi (GenEigsSolver) for lifted matrices beyond the dense limit
)
test_packages=(
  catch2                               # unit tests (Catch2 2.13)
  stress                               # tools/stress-ctest.sh: the suite beside a CPU load
  libbenchmark-dev                     # tools/bench (Google Benchmark)
  libopenmpi-dev openmpi-bin           # vipro sweep across machines (MPI)
  clang                                # libFuzzer for the scene loader (tools/fuzz.sh)
  python3-dev pybind11-dev             # the Python package (import vipro)
  python3-pip python3-venv             # pip install . (pyproject.toml, offline) and its test's venv
  python3-numpy python3-pytest         # its arrays and its tests
  python3-scipy python3-networkx       # tests/validation: references computed outside vipro
  python3-matplotlib                   # the Python examples' figures (examples/python)
)

packages=("${app_packages[@]}")
case "${1:-}" in
  "") packages+=("${test_packages[@]}") ;;
  --app) ;;
  *) echo "usage: tools/install-deps.sh [--app]" >&2; exit 2 ;;
esac

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps: run as root or install sudo" >&2; exit 1; }
  sudo=sudo
fi
echo "install-deps: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
