#!/bin/sh
# ctest deploy.unit_verify: installs this build's package files into STAGE (as the .deb lays them
# out) and runs `systemd-analyze verify` on saflip-fw.service there. Clean means exit 0 and not a
# line of output: systemd-analyze reports unknown keys and bad values but still exits 0.
#   verify_unit.sh BUILD_DIR STAGE_DIR
set -eu
build=$1
stage=$2
rm -rf "$stage"
DESTDIR="$stage" cmake --install "$build" --prefix /usr --component saflip-fw >/dev/null
# The units saflip-fw.service names (network-online.target, multi-user.target, ...) come from the
# build machine's systemd; --root makes systemd-analyze look for everything under STAGE.
cp -an /lib/systemd/system/. "$stage/lib/systemd/system/"
out=$(systemd-analyze verify --root="$stage" saflip-fw.service 2>&1) && rc=0 || rc=$?
if [ "$rc" -ne 0 ] || [ -n "$out" ]; then
  echo "systemd-analyze verify saflip-fw.service: exit $rc" >&2
  echo "$out" >&2
  exit 1
fi
echo "systemd-analyze verify saflip-fw.service: clean"
