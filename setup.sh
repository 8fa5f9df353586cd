#!/usr/bin/env bash
# cohesim set-up on Debian 12: installs the Debian packages that are missing (nothing if all are there),
# then configures and builds (Release) into build/. Safe to run again: it only does what is left to do.
# Usage: ./setup.sh        (as root, or with sudo available)
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(
  build-essential cmake pkg-config git          # toolchain
  libeigen3-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev zlib1g-dev libgtest-dev   # engine, app, tests
  libboost-math-dev clang-format                 # the diagnosis's distributions (Boost.Math); the tree's format, checked by a test
  liggghts                                       # the DEM peer in cross-checks and benchmarks
  openmpi-bin libopenmpi-dev                     # mpirun and MPI: calibration ensembles across ranks, LIGGGHTS on 2 ranks
  python3-vtk9 python3-numpy                     # VTK's own reader opens the .vtu snapshots in a test (its numpy_support needs numpy)
  python3-glad libosmesa6-dev libglfw3-dev libstb-dev   # render: GL loader generator, off-screen GL, window, font
  xvfb xauth libgl1-mesa-dri                     # a virtual display (and its software GL) for the window tests
  libimgui-dev                                   # the desktop app (Dear ImGui with its GLFW and OpenGL3 backends)
  libopencv-dev ffmpeg                           # video: images and H.264 video (OpenCV's FFmpeg backend); ffprobe in a test
  libavformat-dev libavcodec-dev libavutil-dev libswscale-dev   # video: footage decoding, frame-accurate seeking
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  SUDO=()
  if [[ $EUID -ne 0 ]]; then
    command -v sudo >/dev/null || { echo "setup: need root (or sudo) to install packages" >&2; exit 1; }
    SUDO=(sudo)
  fi
  "${SUDO[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${SUDO[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
echo "setup: done (build/app/cohesim)"
