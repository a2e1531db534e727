#!/bin/sh
# `saflip mavlink dump`: bad flags stop with a message naming the flag and exit code 2 (DESIGN 11).
# Usage: cli_exit_codes.sh SAFLIP
saflip=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
expect() {  # expect CODE PATTERN ARGS...: exit code and a stderr line matching PATTERN
  code=$1 pattern=$2
  shift 2
  "$saflip" "$@" >"$tmp/out" 2>"$tmp/err"
  got=$?
  if [ "$got" -ne "$code" ] || ! grep -q -e "$pattern" "$tmp/err"; then
    echo "FAIL: saflip $* -> exit $got (want $code), stderr: $(cat "$tmp/err")"
    fails=$((fails + 1))
  else
    echo "ok: saflip $* -> $got"
  fi
}
expect 2 "udp" mavlink dump
expect 2 "udp" mavlink dump --udp 70000
expect 2 "udp" mavlink dump --udp port
expect 2 "bogus" mavlink dump --udp 14550 --bogus
expect 2 "count" mavlink dump --udp 14550 --count 0
expect 2 "stop-after" mavlink dump --udp 14550 --stop-after -1
expect 2 "--key: expected 64 hex digits" mavlink dump --udp 0 --key 1234
expect 2 "--key: expected 64 hex digits" mavlink dump --udp 0 --key zz02030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f
expect 2 "--bind: '1.2.3' is not an IPv4 address" mavlink dump --udp 0 --bind 1.2.3
# A port someone else holds exclusively (a bound socket without SO_REUSEADDR) is bad input too:
# the message names --udp. Port 1 needs privileges, so binding it fails for a normal user.
if [ "$(id -u)" -ne 0 ]; then
  expect 2 "--udp 1" mavlink dump --udp 1
fi
expect 2 "--bind 192.0.2.1" mavlink dump --udp 0 --bind 192.0.2.1
[ "$fails" -eq 0 ]
