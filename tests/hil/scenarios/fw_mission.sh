#!/bin/sh
# HIL mission: the real saflip-fw flies a mission against `saflip sim serve` (issue 11): the
# simulated VLP-16 over UDP, the DroneCAN IMU on the vcan, the autopilot (PX4 or ArduPilot at the
# link) and its camera over MAVLink 2 UDP, with the faults CASE names. Then mission_check.py
# asserts the outcome CASE expects on the flight scored from ground truth.
# Usage: fw_mission.sh SAFLIP SAFLIP_FW MISSION AUTOPILOT CHECK_PY CASE [SERVE_ARGS...]
#   CASE full: no fault; sim run's bars. lidar_faults, imu_stop, offboard_pause, link_lost:
#   the faults are sim serve's SERVE_ARGS. flood: garbage UDP to the LiDAR and MAVLink ports and
#   malformed CAN frames on the bus from 15 s to 25 s. sigterm / sigkill: the firmware is signalled
#   25 s after it started; its flight log must read back with @mcap/core: these cases take
#   NODE NODE_PATH READER_DIR (tests/log/mcap_reader) before the SERVE_ARGS.
set -u
saflip=$1 fw=$2 mission=$3 autopilot=$4 check=$5 case=$6
shift 6
case "$case" in
  sigterm | sigkill) export SAFLIP_NODE="$1" NODE_PATH="$2" SAFLIP_MCAP_READER_DIR="$3"; shift 3 ;;
esac
out="$HIL_WORK/out"
cfg="$HIL_WORK/fw.yaml"
rm -rf "$out" "$cfg" "$HIL_WORK/flood.log"
mkdir -p "$out"
t_start=$(date +%s.%N)
"$saflip" sim serve "$mission" --write-fw-config "$cfg" --autopilot "$autopilot" --can "$HIL_IFACE" --out "$out" \
  "$@" >"$HIL_WORK/serve.out" 2>"$HIL_WORK/serve.log" &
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
"$fw" --config "$cfg" >"$HIL_WORK/fw.out" 2>"$HIL_WORK/fw.log" &
fw_pid=$!
case "$case" in
  flood)
    sleep 15
    python3 - "$HIL_IFACE" >"$HIL_WORK/flood.log" 2>&1 <<'PY' &
import os, random, socket, struct, sys, time
rng = random.Random(11)
udp = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
udp.bind(("127.0.0.1", 0))  # a foreign source
can = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
can.bind((sys.argv[1],))
sent = {"lidar": 0, "mavlink_fw": 0, "mavlink_serve": 0, "can": 0}
end = time.monotonic() + 10
while time.monotonic() < end:
    for port, key in ((2368, "lidar"), (14540, "mavlink_fw"), (14580, "mavlink_serve")):
        n = rng.choice((1, 17, 280, 1206, 1500))
        data = bytes(rng.getrandbits(8) for _ in range(n))
        if key != "lidar" and rng.random() < 0.5:
            data = b"\xfd" + data[1:]  # looks like a MAVLink 2 frame start
        udp.sendto(data, ("127.0.0.1", port))
        sent[key] += 1
    # DroneCAN-looking frames from the IMU's node: RawIMU id, garbage payloads and tail bytes.
    can_id = (8 << 24) | (1003 << 8) | 42 | socket.CAN_EFF_FLAG
    dlc = rng.randint(0, 8)
    can.send(struct.pack("=IB3x8s", can_id, dlc, bytes(rng.getrandbits(8) for _ in range(8))))
    sent["can"] += 1
    time.sleep(0.005)
print(sent)
PY
    ;;
  sigterm | sigkill)
    sleep 25
    kill -s "$(echo "$case" | sed 's/^sig//' | tr a-z A-Z)" "$fw_pid"
    echo "sent $case to saflip-fw"
    ;;
esac
wait "$serve"
serve_rc=$?
# After the mission the firmware stops by itself (DONE and control taken back); after a link
# loss it holds until told to stop.
i=0
while kill -0 "$fw_pid" 2>/dev/null && [ $i -lt 50 ]; do i=$((i + 1)); sleep 0.1; done
if kill -0 "$fw_pid" 2>/dev/null; then
  echo "saflip-fw still running after sim serve ended: SIGTERM"
  kill -TERM "$fw_pid"
fi
wait "$fw_pid"
fw_rc=$?
t_end=$(date +%s.%N)
echo "--- saflip-fw (exit $fw_rc), last lines:"; tail -n 6 "$HIL_WORK/fw.log"
echo "--- sim serve (exit $serve_rc):"; grep -v " s fw: \|: t = " "$HIL_WORK/serve.log"; cat "$HIL_WORK/serve.out"
[ -s "$HIL_WORK/flood.log" ] && echo "--- flood: $(cat "$HIL_WORK/flood.log")"
echo "--- wall time: $(awk "BEGIN { printf \"%.1f\", $t_end - $t_start }") s"
python3 "$check" "$case" "$out" "$mission" "$HIL_WORK" "$fw_rc" "$serve_rc"
