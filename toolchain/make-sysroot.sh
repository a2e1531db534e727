#!/usr/bin/env bash
# Builds a Debian 11 (bullseye) sysroot for cross-building saflip-fw: the C library, libstdc++ 10
# and the -dev packages the flight code and its tests link, all from Debian's own packages.
# Bullseye's glibc 2.31 is Ubuntu 20.04's, the NUC's system (../shared/notes/cross-deploy.md).
#
#   toolchain/make-sysroot.sh amd64|arm64 [DIR]     (DIR defaults to build/sysroot/<arch>)
#
# Idempotent and cached: a finished sysroot carries a stamp naming the suite and package list;
# when the stamp matches, the script does nothing. Change the list below and it rebuilds.
#
# Recipe (the note's, checked): debootstrap's first stage only downloads (--foreign: no target
# binaries run, so no emulator is needed for arm64), every downloaded .deb is unpacked with
# dpkg-deb -x, absolute symlinks become relative (so they resolve inside DIR, not on the build
# machine), and the program loader sits where libc.so's linker script names it.
set -euo pipefail

usage() {
  echo "usage: $0 amd64|arm64 [DIR]" >&2
  exit 2
}
[ $# -ge 1 ] && [ $# -le 2 ] || usage
arch=$1
case "$arch" in
  amd64) triplet=x86_64-linux-gnu loader=lib64/ld-linux-x86-64.so.2 ;;
  arm64) triplet=aarch64-linux-gnu loader=lib/ld-linux-aarch64.so.1 ;;
  *) echo "$0: architecture '$arch': expected amd64 or arm64" >&2; exit 2 ;;
esac
repo=$(cd "$(dirname "$0")/.." && pwd)
dir=${2:-$repo/build/sysroot/$arch}
suite=bullseye
mirror=${SAFLIP_DEBIAN_MIRROR:-http://deb.debian.org/debian}

# What the flight code links (C library, C++ library, kernel headers, yaml-cpp for the firmware's
# configuration) and what its tests link (GoogleTest/GoogleMock 1.10, nlohmann-json for the golden
# vectors and the Ouster metadata reader). Not here, on purpose: Eigen (bullseye has 3.3.9, the
# code needs 3.4) and CLI11 (not packaged in bullseye). Both are header-only, so the toolchain
# files point find_package at the build machine's Eigen 3.4 and CLI11 2.x headers; no library of
# the build machine is linked.
packages=(
  libc6-dev linux-libc-dev libgcc-10-dev libstdc++-10-dev
  libyaml-cpp-dev
  libgtest-dev libgmock-dev nlohmann-json3-dev
)

# Header-only libraries newer than bullseye's, taken from the build machine (toolchain/install-deps.sh
# installs them) and laid over the sysroot: only their headers and CMake package files, so
# find_package finds them inside the sysroot like everything else. Re-laid when their version on
# the build machine changes, without downloading bullseye again.
overlay=(/usr/include/eigen3 /usr/share/eigen3/cmake /usr/include/CLI /usr/share/cmake/CLI11)
overlay_packages=(libeigen3-dev libcli11-dev)

lay_overlay() {  # $1: sysroot
  for f in "${overlay[@]}"; do
    [ -e "$f" ] || { echo "make-sysroot: $f is missing (toolchain/install-deps.sh installs it)" >&2; exit 1; }
    "${sudo_cmd[@]}" rm -rf "$1$f"
    "${sudo_cmd[@]}" mkdir -p "$1$(dirname "$f")"
    "${sudo_cmd[@]}" cp -a "$f" "$1$(dirname "$f")/"
  done
  overlay_text >"$1/.saflip-overlay"
}
overlay_text() {
  dpkg-query -W -f='${Package} ${Version}\n' "${overlay_packages[@]}"
}

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  sudo_cmd=(sudo)
fi

stamp_text="saflip sysroot v4: $suite $arch ${packages[*]}"
if [ -f "$dir/.saflip-sysroot" ] && [ "$(cat "$dir/.saflip-sysroot")" = "$stamp_text" ]; then
  if [ ! -f "$dir/.saflip-overlay" ] || [ "$(cat "$dir/.saflip-overlay")" != "$(overlay_text)" ]; then
    lay_overlay "$dir"
    echo "make-sysroot: $dir: laid the build machine's $(overlay_text | tr '\n' ' ')"
  fi
  echo "make-sysroot: $dir is up to date ($suite $arch)"
  exit 0
fi

# Build beside the destination, then move into place: an interrupted run never leaves a
# half-built sysroot that a later run would take for finished.
work="$dir.partial"
"${sudo_cmd[@]}" rm -rf "$work"
mkdir -p "$(dirname "$dir")"
include=$(IFS=,; echo "${packages[*]}")
echo "make-sysroot: downloading $suite $arch into $work"
"${sudo_cmd[@]}" debootstrap --variant=minbase --foreign --arch="$arch" --include="$include" \
  "$suite" "$work" "$mirror" >"$work.log" 2>&1 || {
  echo "make-sysroot: debootstrap failed; its log:" >&2
  tail -n 30 "$work.log" >&2
  exit 1
}

# The first stage unpacks only the base system; the included packages are downloaded but not
# unpacked. Unpack all of them (dpkg-deb runs nothing from the package). Their shlibs and symbols
# files are gathered in DIR/DEBIAN/, which makes DIR look like one package build tree to
# dpkg-shlibdeps: with -SDIR and -lDIR/...lib dirs it computes the package's Depends: from
# bullseye's own symbol versions, never the build machine's (deploy/cpack_project_config.cmake.in).
debs=("$work"/var/cache/apt/archives/*.deb)
echo "make-sysroot: unpacking ${#debs[@]} packages"
"${sudo_cmd[@]}" mkdir -p "$work/DEBIAN"
shlibs=$(mktemp)
symbols=$(mktemp)
ctrl=$(mktemp -d)
for deb in "${debs[@]}"; do
  "${sudo_cmd[@]}" dpkg-deb -x "$deb" "$work"
  rm -rf "$ctrl" && mkdir -p "$ctrl"
  dpkg-deb -e "$deb" "$ctrl"
  [ ! -f "$ctrl/shlibs" ] || cat "$ctrl/shlibs" >>"$shlibs"
  [ ! -f "$ctrl/symbols" ] || cat "$ctrl/symbols" >>"$symbols"
done
"${sudo_cmd[@]}" cp "$shlibs" "$work/DEBIAN/shlibs"
"${sudo_cmd[@]}" cp "$symbols" "$work/DEBIAN/symbols"
rm -rf "$shlibs" "$symbols" "$ctrl"

# Absolute symlinks (e.g. libm.so -> /lib/x86_64-linux-gnu/libm.so.6) would point into the build
# machine's own libraries; rewrite each relative to its own folder so it resolves inside DIR.
while IFS= read -r -d '' link; do
  target=$(readlink "$link")
  rel=$(realpath -m --relative-to="$(dirname "$link")" "$work$target")
  "${sudo_cmd[@]}" ln -sfn "$rel" "$link"
done < <(find "$work" -type l -lname '/*' -print0)

# Some CMake package files name their files by absolute path on the target (yaml-cpp 0.6.3:
# IMPORTED_LOCATION "/usr/lib/.../libyaml-cpp.so.0.6.3"); make those paths name the sysroot, which
# the toolchain files always set.
grep -rlZ --include='*.cmake' '"/usr/' "$work/usr/lib" "$work/usr/share" 2>/dev/null |
  xargs -0 -r "${sudo_cmd[@]}" sed -i 's#"/usr/#"${CMAKE_SYSROOT}/usr/#g; s#"/usr")#"${CMAKE_SYSROOT}/usr")#g'

# libc.so's linker script names the loader by its absolute path, which the linker looks up under
# the sysroot; make sure it is there (lib64 is not a link to usr/lib64 in every layout).
if [ ! -e "$work/$loader" ]; then
  real=$(cd "$work" && find lib/"$triplet" usr/lib/"$triplet" -maxdepth 1 -name 'ld-*.so*' -print -quit)
  [ -n "$real" ] || { echo "make-sysroot: no program loader in $work" >&2; exit 1; }
  "${sudo_cmd[@]}" mkdir -p "$work/$(dirname "$loader")"
  "${sudo_cmd[@]}" ln -sfn "$(realpath -m --relative-to="$work/$(dirname "$loader")" "$work/$real")" "$work/$loader"
fi
[ -e "$work/usr/lib64/ld-linux-x86-64.so.2" ] || [ "$arch" != amd64 ] ||
  { "${sudo_cmd[@]}" mkdir -p "$work/usr/lib64" &&
    "${sudo_cmd[@]}" ln -sfn "../../$loader" "$work/usr/lib64/ld-linux-x86-64.so.2"; }

# The downloaded .debs are 60 MB the build never reads again.
"${sudo_cmd[@]}" rm -rf "$work"/var/cache/apt/archives/*.deb "$work/debootstrap/debpaths"
if [ -n "${SUDO_UID:-}" ] || [ "$(id -u)" -ne 0 ]; then
  "${sudo_cmd[@]}" chown -R "$(id -u):$(id -g)" "$work"
fi

for f in "$loader" usr/lib/"$triplet"/libstdc++.so.6 usr/include/yaml-cpp/yaml.h usr/include/gtest/gtest.h DEBIAN/symbols; do
  [ -e "$work/$f" ] || { echo "make-sysroot: $work lacks $f" >&2; exit 1; }
done
lay_overlay "$work"
echo "$stamp_text" >"$work/.saflip-sysroot"
"${sudo_cmd[@]}" rm -rf "$dir"
mv "$work" "$dir"
rm -f "$work.log"
echo "make-sysroot: $dir ready ($suite $arch, glibc $(basename "$(readlink -f "$dir/$loader")"))"
