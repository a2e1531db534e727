#!/bin/sh
# HIL mission: the real saflip-fw flies a mission against `saflip sim serve` (issue 11): the
# simulated VLP-16 over UDP, the DroneCAN IMU on the vcan, the autopilot (PX4 or ArduPilot at the
# link) and its camera over MAVLink 2 UDP. Then mission_check.py asserts sim run's bars on the
# flight scored from ground truth, and captures.csv rows == CAMERA_TRIGGERs the camera sent.
# Usage: fw_mission.sh SAFLIP SAFLIP_FW MISSION AUTOPILOT CHECK_PY
set -u
saflip=$1 fw=$2 mission=$3 autopilot=$4 check=$5
out="$HIL_WORK/out"
cfg="$HIL_WORK/fw.yaml"
rm -rf "$out" "$cfg"
mkdir -p "$out"
t_start=$(date +%s.%N)
"$saflip" sim serve "$mission" --write-fw-config "$cfg" --autopilot "$autopilot" --can "$HIL_IFACE" --out "$out" \
  >"$HIL_WORK/serve.out" 2>"$HIL_WORK/serve.log" &
serve=$!
# The devices are up when serve says it is serving (the world is built, the sockets are open).
i=0
until grep -q ": serving " "$HIL_WORK/serve.log" 2>/dev/null; do
  i=$((i + 1))
  if [ $i -gt 300 ] || ! kill -0 "$serve" 2>/dev/null; then
    echo "sim serve did not come up:"; cat "$HIL_WORK/serve.log"; exit 1
  fi
  sleep 0.1
done
"$fw" --config "$cfg" --check || { echo "saflip-fw --check refused the written configuration"; kill "$serve"; exit 1; }
"$fw" --config "$cfg" >"$HIL_WORK/fw.out" 2>"$HIL_WORK/fw.log"
fw_rc=$?
wait "$serve"
serve_rc=$?
t_end=$(date +%s.%N)
echo "--- saflip-fw (exit $fw_rc), last lines:"; tail -n 6 "$HIL_WORK/fw.log"
echo "--- sim serve (exit $serve_rc):"; grep -v ": fw: \|: t = " "$HIL_WORK/serve.log"; cat "$HIL_WORK/serve.out"
echo "--- wall time: $(awk "BEGIN { printf \"%.1f\", $t_end - $t_start }") s"
rc=0
[ "$fw_rc" -eq 0 ] || { echo "saflip-fw exited $fw_rc"; rc=1; }
[ "$serve_rc" -eq 0 ] || { echo "sim serve exited $serve_rc"; rc=1; }
python3 "$check" "$out" "$mission" || rc=1
exit $rc
