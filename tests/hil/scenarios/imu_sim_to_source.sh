#!/bin/sh
# HIL scenario 1: `saflip can sim-imu` on vcan -> saflip's DroneCAN IMU source (hil_imu_probe).
#   a) clean bus: every sample at the right rate with the profile's values, nothing lost;
#   b) 10 % frame drop: lost transfers counted, the rate reflects the loss, nothing crashes;
#   then in both runs the device stops and staleness is reported within the limit.
# Usage: imu_sim_to_source.sh SAFLIP PROBE PROFILE
set -u
saflip=$1 probe=$2 profile=$3
rc=0
run() {  # run NAME DROP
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
  if [ "$probe_rc" -ne 0 ] || [ "$sim_rc" -ne 0 ]; then
    echo "[$1] FAILED"
    rc=1
  fi
}
run clean 0
run drop10 0.1
exit $rc
