#!/usr/bin/env bash
# Installs exactly the Debian packages saflip builds, tests and benchmarks with (DESIGN 2).
# Non-interactive and idempotent: safe to run again on a machine that already has them.
set -euo pipefail

packages=(
  # build
  cmake ninja-build g++ clang-14 libclang-rt-14-dev clang-format-14 clang-tidy-14
  # core and everywhere
  libeigen3-dev
  # host tools: configuration files, command lines, JSON outputs
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  # tests and benchmarks (nanoflann only as a benchmark baseline)
  libgtest-dev libgmock-dev libbenchmark-dev libnanoflann-dev python3
  # simulator (sim/world): Embree 3 ray casting, Assimp site-model loading
  libembree-dev libassimp-dev
  # saflip-calib (calib/): Ceres 2.1 for the bundle adjustment and extrinsic solve; OpenCV for
  # chessboard detection only (libopencv-dev ships the CMake config; calib3d, imgproc, imgcodecs)
  libceres-dev
  libopencv-dev
  # HIL tests (tests/hil): User-Mode Linux gives a kernel with vcan where the host has no CAN;
  # can-utils (cansend/candump) for interoperation; iproute2 (`ip`) creates the vcan link
  user-mode-linux can-utils iproute2
  # the executive's latency benchmark (bench/executive_latency.cpp) runs cyclictest beside it
  rt-tests
  # images and reconstruction (sim/render, sim/reconstruct): PNG files, COLMAP's SQLite database,
  # COLMAP itself (run as a program) and CloudCompare (the recon tests' independent C2M check)
  libpng-dev libsqlite3-dev colmap cloudcompare
  # cross builds for the vehicle (toolchain/make-sysroot.sh, the nuc and aarch64 presets):
  # debootstrap downloads the Debian bullseye sysroots
  debootstrap
  # lld links both targets against their sysroot
  lld
  # qemu-aarch64 runs the aarch64 tests on this machine
  qemu-user
  # dpkg-shlibdeps computes the package's library dependencies for the target
  dpkg-dev
  # systemd-analyze verify checks the service unit (deploy.unit_verify)
  systemd
)

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  sudo_cmd=(sudo)
fi

export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${packages[@]}" >/dev/null
# The MCAP read-back test (tests/sim) runs the official @mcap/core reader on Node.js. Machine
# images ship Node 20 with npm; only a machine without npm gets Debian's (which also works).
if ! command -v npm >/dev/null 2>&1; then
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends nodejs npm >/dev/null
fi
echo "install-deps: ${#packages[@]} packages present"
