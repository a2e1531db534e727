#!/usr/bin/env bash
# ctest deploy.install_bullseye (label `deploy`, needs root): installs the package this build made
# into a real Debian bullseye system (a debootstrap root, made once and kept under the build tree)
# the way an operator installs it on the vehicle, `apt-get install ./saflip-fw_*.deb`, which also
# proves the computed Depends: are installable there; then, inside that root:
#   - the installed `saflip-fw --check` accepts the installed configuration (exit 0),
#   - `saflip-fw --version` runs,
#   - postinst made the system user and its log directory,
#   - reinstalling keeps an operator's edit of the conffile,
#   - purge removes it all.
#   install_test.sh PACKAGE_DIR ROOT
set -euo pipefail
package_dir=$1
root=$2
mirror=${SAFLIP_DEBIAN_MIRROR:-http://deb.debian.org/debian}

if [ "$(id -u)" -ne 0 ]; then
  echo "install_test: needs root (debootstrap, chroot); skipped"
  exit 77
fi
debs=("$package_dir"/saflip-fw_*.deb)
[ ${#debs[@]} -eq 1 ] && [ -f "${debs[0]}" ] || { echo "install_test: expected one saflip-fw_*.deb in $package_dir (run cpack first)" >&2; exit 1; }
deb=${debs[0]}
arch=$(dpkg-deb -f "$deb" Architecture)
[ "$arch" = "$(dpkg --print-architecture)" ] || { echo "install_test: $deb is for $arch; this machine runs only its own architecture in a chroot" >&2; exit 77; }

if [ ! -f "$root/.saflip-root" ]; then
  rm -rf "$root.partial"
  echo "install_test: making a bullseye root in $root (a few minutes, once)"
  debootstrap --variant=minbase bullseye "$root.partial" "$mirror" >"$root.log" 2>&1 ||
    { tail -n 30 "$root.log" >&2; exit 1; }
  echo "bullseye minbase from $mirror" >"$root.partial/.saflip-root"
  rm -rf "$root"
  mv "$root.partial" "$root"
fi

in_root() { chroot "$root" /usr/bin/env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin DEBIAN_FRONTEND=noninteractive "$@"; }
cp /etc/resolv.conf "$root/etc/resolv.conf" 2>/dev/null || true
cp "$deb" "$root/tmp/saflip-fw.deb"
in_root apt-get -qq update
in_root dpkg --purge saflip-fw >/dev/null 2>&1 || true

echo "install_test: apt-get install ./$(basename "$deb") (Depends: $(dpkg-deb -f "$deb" Depends))"
in_root apt-get install -y -qq --no-install-recommends /tmp/saflip-fw.deb >/dev/null
in_root dpkg -s saflip-fw | grep -q '^Status: install ok installed'

fail() { echo "install_test: $*" >&2; exit 1; }
in_root /usr/bin/saflip-fw --version || fail "saflip-fw --version failed"
in_root /usr/bin/saflip-fw --config /etc/saflip/saflip.yaml --check || fail "saflip-fw --check on /etc/saflip/saflip.yaml exited $?"
in_root getent passwd saflip >/dev/null || fail "postinst made no user saflip"
[ "$(in_root stat -c %U:%G /var/log/saflip)" = saflip:saflip ] || fail "/var/log/saflip is not saflip's"
[ -f "$root/lib/systemd/system/saflip-fw.service" ] || fail "no unit installed"

# An operator's edit survives a reinstall (conffile).
echo "# edited on the vehicle" >>"$root/etc/saflip/saflip.yaml"
in_root dpkg -i --force-confold /tmp/saflip-fw.deb >/dev/null
grep -q "edited on the vehicle" "$root/etc/saflip/saflip.yaml" || fail "reinstall overwrote the operator's /etc/saflip/saflip.yaml"

in_root dpkg --purge saflip-fw >/dev/null
[ ! -e "$root/etc/saflip/saflip.yaml" ] || fail "purge left /etc/saflip/saflip.yaml"
! in_root getent passwd saflip >/dev/null || fail "purge left the user saflip"
echo "install_test: $(basename "$deb") installs, checks its configuration and purges cleanly in bullseye"
