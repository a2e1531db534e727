#!/bin/sh
# HIL scenario 2: interoperation with can-utils, the Linux community's own tools.
#   a) golden.json's frames (from pydronecan) sent with `cansend` (single-frame cases) and
#      `canplayer` (multi-frame cases: see golden_interop.py) are decoded by `saflip can dump`
#      into exactly pydronecan's decoded fields, and malformed frames sent before them (bad CRC,
#      wrong toggle, unknown type, wrong DLC, missing start) are counted by reason and dropped;
#   b) `saflip can send` encodes the same messages with saflip's codec; `candump` records frames
#      equal to the golden frames.
# Usage: can_utils_interop.sh SAFLIP GOLDEN_JSON HELPER_PY
set -u
saflip=$1 golden=$2 helper=$3
w=$HIL_WORK
rc=0
t0=$(date +%s%N)
step() { echo "[$(( ($(date +%s%N) - t0) / 1000000 )) ms] $*"; }

# Waits until FILE contains PATTERN (a process announced it is listening), at most 5 s.
wait_for() {
  i=0
  while ! grep -q "$2" "$1" 2>/dev/null; do
    i=$((i + 1))
    [ $i -gt 100 ] && { echo "timeout waiting for '$2' in $1"; return 1; }
    sleep 0.05
  done
}

# a) cansend -> saflip can dump
step "start dump"
"$saflip" can dump --iface "$HIL_IFACE" --json --count 9 --stop-after 15 >"$w/dump.jsonl" 2>"$w/dump.err" &
dump=$!
wait_for "$w/dump.err" listening || rc=1
# Malformed frames first (each must be counted under its reason), then the golden frames.
step "dump ready"
python3 "$helper" bad-frames "$golden" | sed "s/^/(0.000000) $HIL_IFACE /" >"$w/bad.log"
canplayer -t -g 1 -I "$w/bad.log" || { echo "canplayer (malformed frames) failed"; rc=1; }
python3 "$helper" cansend-args "$golden" >"$w/cansend.txt"
while read -r frame; do
  cansend "$HIL_IFACE" "$frame" || { echo "cansend $frame failed"; rc=1; }
done <"$w/cansend.txt"
python3 "$helper" canplayer-log "$golden" "$HIL_IFACE" >"$w/canplayer.log"
canplayer -t -g 1 -I "$w/canplayer.log" || { echo "canplayer failed"; rc=1; }
step "frames sent"
wait "$dump" || { echo "saflip can dump exited $?"; rc=1; }
echo "dump: $(cat "$w/dump.err")"
python3 "$helper" check-dump "$golden" "$w/dump.jsonl" || rc=1
python3 "$helper" check-summary "$golden" "$w/dump.err" || rc=1

# b) saflip can send -> candump
step "dump checked"
python3 "$helper" send-jsonl "$golden" >"$w/send.jsonl"
candump -L "$HIL_IFACE" >"$w/candump.log" 2>"$w/candump.err" &
cd_pid=$!
# candump says nothing when it is ready: send a marker (standard id 7FF) until it shows up.
i=0
until grep -q " 7FF#" "$w/candump.log" 2>/dev/null; do
  i=$((i + 1))
  [ $i -gt 50 ] && { echo "candump never recorded the marker"; rc=1; break; }
  cansend "$HIL_IFACE" "7FF#"
  sleep 0.1
done
"$saflip" can send --iface "$HIL_IFACE" --file "$w/send.jsonl" || { echo "saflip can send failed"; rc=1; }
cansend "$HIL_IFACE" "7FE#"  # end marker: everything before it has been recorded
i=0
until grep -q " 7FE#" "$w/candump.log" 2>/dev/null; do
  i=$((i + 1))
  [ $i -gt 50 ] && { echo "candump never recorded the end marker"; rc=1; break; }
  sleep 0.1
done
kill "$cd_pid"
wait "$cd_pid" 2>/dev/null
step "candump stopped"
python3 "$helper" check-candump "$golden" "$w/candump.log" || rc=1
exit $rc
