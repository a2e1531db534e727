#!/bin/sh
# Runner self-test: passes only when the runner's promises hold (a vcan that is up, lo up, a
# writable work dir on the host filesystem, arguments passed through intact).
set -eu
if [ "$#" -ne 2 ] || [ "$1" != "with space" ] || [ "$2" != "it's" ]; then
  echo "selftest: arguments not passed through: $*"
  exit 1
fi
ip -details link show "$HIL_IFACE" | grep -q vcan
ip link show "$HIL_IFACE" | grep -q ',UP'
ip link show lo | grep -q ',UP'
echo marker > "$HIL_WORK/marker"
echo "selftest: $HIL_MODE ok"
