#!/bin/sh
# `saflip can`: bad flags, bad files and a missing interface stop with a message naming the flag
# or file, and exit code 2 (DESIGN 11). Usage: cli_exit_codes.sh SAFLIP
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
expect 2 "node" can sim-imu --iface vcan0 --node 0 --rate 100
expect 2 "node" can sim-imu --iface vcan0 --node 128 --rate 100
expect 2 "rate" can sim-imu --iface vcan0 --node 10 --rate 0
expect 2 "drop" can sim-imu --iface vcan0 --node 10 --rate 100 --drop 1.5
expect 2 "iface" can sim-imu --node 10 --rate 100
expect 2 "rate" can sim-imu --iface vcan0 --node 10
expect 2 "bogus" can dump --iface vcan0 --bogus
printf 't_s,omega_x,omega_y,omega_z,f_x,f_y,f_z\n0,1,2,3,4,5,6\n1,1,2,x,4,5,6\n' >"$tmp/bad.csv"
expect 2 "bad.csv:3: expected 7 finite numbers" can sim-imu --iface vcan0 --node 10 --rate 100 --profile "$tmp/bad.csv"
expect 2 "--profile .*cannot open" can sim-imu --iface vcan0 --node 10 --rate 100 --profile "$tmp/none.csv"
echo '{"type":"uavcan.protocol.NodeStatus","source_node_id":1,"priority":1,"transfer_id":0,"fields":{"uptime_sec":1,"health":9,"mode":0,"sub_mode":0,"vendor_specific_status_code":0}}' >"$tmp/bad.jsonl"
expect 2 'bad.jsonl:1: key "health": expected at most 3' can send --iface vcan0 --file "$tmp/bad.jsonl"
echo '{"type":"x"}' >"$tmp/nokey.jsonl"
expect 2 'nokey.jsonl:1: missing key "source_node_id"' can send --iface vcan0 --file "$tmp/nokey.jsonl"
# A missing interface (or, on this kernel, no CAN at all) is bad input too.
expect 2 "--iface saflipnone0" can dump --iface saflipnone0
expect 2 "--iface saflipnone0" can sim-imu --iface saflipnone0 --node 10 --rate 100
echo '{"type":"uavcan.protocol.NodeStatus","source_node_id":1,"priority":1,"transfer_id":0,"fields":{"uptime_sec":1,"health":0,"mode":0,"sub_mode":0,"vendor_specific_status_code":0}}' >"$tmp/ok.jsonl"
expect 2 "--iface saflipnone0" can send --iface saflipnone0 --file "$tmp/ok.jsonl"
[ "$fails" -eq 0 ]
