#!/bin/sh
# HIL scenario 1: `saflip can sim-imu` on vcan -> saflip's DroneCAN IMU source (hil_imu_probe).
#   a) clean bus: every sample at the right rate with the profile's values, nothing lost;
#   b) 10 % frame drop: lost transfers counted, the rate reflects the loss, nothing crashes;
#   then in both runs the device stops and staleness is reported within the limit.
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
run clean 0
run drop10 0.1
exit $rc
