#!/bin/sh
# HIL scenario 1: `saflip can sim-imu` on vcan -> saflip's DroneCAN IMU source (hil_imu_probe).
#   a) clean bus: every sample at the right rate with the profile's values, nothing lost;
#   b) 10 % frame drop: lost transfers counted, the rate reflects the loss, nothing crashes;
#   then in both runs the device stops and staleness is reported within the limit; saflip's IMU
#   source publishes its own NodeStatus (seen by candump);
#   c) corrupted and reordered frames, watched by `saflip can dump`: bad CRCs and broken sequences
#      are counted by reason, every delivered transfer is whole, nothing crashes.
# Usage: imu_sim_to_source.sh SAFLIP PROBE PROFILE
set -u
saflip=$1 probe=$2 profile=$3
rc=0
# One run of device + probe; returns the probe's verdict. Sets $skipped when the device itself
# could not keep its rate (it skipped ticks: the machine was overloaded), which says nothing
# about saflip's receive side.
run_once() {  # run_once NAME DROP
  "$saflip" can sim-imu --iface "$HIL_IFACE" --node 10 --rate 100 --profile "$profile" --drop "$2" \
    --seed 7 --stop-after 3 2>"$HIL_WORK/sim-$1.log" &
  sim=$!
  "$probe" --iface "$HIL_IFACE" --node 10 --rate 100 --profile "$profile" --drop "$2" \
    --duration 1.5 --stale-limit 0.1 >"$HIL_WORK/probe-$1.json"
  probe_rc=$?
  wait "$sim"
  sim_rc=$?
  echo "[$1] probe: $(cat "$HIL_WORK/probe-$1.json")"
  echo "[$1] sim-imu (exit $sim_rc): $(cat "$HIL_WORK/sim-$1.log")"
  skipped=0
  grep -q '"skipped_ticks":0[,}]' "$HIL_WORK/sim-$1.log" || skipped=1
  [ "$probe_rc" -eq 0 ] && [ "$sim_rc" -eq 0 ]
}
run() {  # run NAME DROP: up to 3 attempts, retrying only when the device skipped ticks
  for attempt in 1 2 3; do
    if run_once "$1" "$2"; then
      return 0
    fi
    if [ "$skipped" -eq 0 ]; then
      break
    fi
    echo "[$1] the simulated device skipped ticks (overloaded machine): attempt $attempt again"
  done
  echo "[$1] FAILED"
  rc=1
}
# saflip's own NodeStatus (the probe's IMU source runs as node 100, priority LOW):
# id 0x18015564, recorded with can-utils' candump and a hardware-style filter.
candump -L "$HIL_IFACE,18015564:1FFFFFFF" >"$HIL_WORK/own-nodestatus.log" 2>/dev/null &
cd_pid=$!
run clean 0
kill "$cd_pid"
wait "$cd_pid" 2>/dev/null
n_own=$(grep -c "18015564#" "$HIL_WORK/own-nodestatus.log")
echo "[clean] saflip's own NodeStatus frames seen by candump: $n_own"
[ "$n_own" -ge 2 ] || { echo "[clean] saflip did not publish its NodeStatus"; rc=1; }
run drop10 0.1

# c) corrupt + reorder
"$saflip" can dump --iface "$HIL_IFACE" --json --stop-after 30 >"$HIL_WORK/faults.jsonl" 2>"$HIL_WORK/faults-dump.log" &
dump=$!
i=0
until grep -q listening "$HIL_WORK/faults-dump.log" 2>/dev/null || [ $i -gt 100 ]; do i=$((i + 1)); sleep 0.05; done
"$saflip" can sim-imu --iface "$HIL_IFACE" --node 10 --rate 100 --corrupt 0.05 --reorder 0.05 --seed 3 \
  --stop-after 2 2>"$HIL_WORK/sim-faults.log"
sim_rc=$?
sleep 0.3
kill -TERM "$dump"  # dump stops on SIGTERM and still reports its summary
wait "$dump"
dump_rc=$?
echo "[faults] sim-imu (exit $sim_rc): $(cat "$HIL_WORK/sim-faults.log")"
echo "[faults] dump (exit $dump_rc): $(tail -n 1 "$HIL_WORK/faults-dump.log")"
python3 - "$HIL_WORK/faults.jsonl" "$HIL_WORK/faults-dump.log" <<'PY' || rc=1
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
summary = json.loads(open(sys.argv[2]).read().strip().splitlines()[-1])["summary"]
d = summary["dropped"]
imu = [l for l in lines if l["type"] == "uavcan.equipment.ahrs.RawIMU"]
checks = {
    "bad_crc_counted": d["bad_crc"] > 0,
    "broken_sequences_counted": d["wrong_toggle"] + d["missing_start"] + d["abandoned"] > 0,
    "whole_transfers_delivered": len(imu) > 20 and all(l["source_node_id"] == 10 for l in lines),
    "delivered_plus_dropped_accounted": summary["transfers"] == len(lines) + d["decode_failed"],
}
print("[faults]", json.dumps(checks), "delivered", len(imu), "RawIMU")
sys.exit(0 if all(checks.values()) else 1)
PY
[ "$sim_rc" -eq 0 ] && [ "$dump_rc" -eq 0 ] || rc=1
exit $rc
