# saflip-fw --check must refuse this with exit code 2 naming key 'calibration.extrinsics_file' (a camera file, not an extrinsics file)
# saflip-fw configuration (DESIGN 8): the devices on the vehicle, the autopilot link, the loop and
# the mission. Install as /etc/saflip/saflip.yaml and run `saflip-fw --config /etc/saflip/saflip.yaml
# --check` after every edit: it opens no device and names the file, line and key of any mistake.
# Relative paths are relative to this file's folder. Only `true` / `false` are booleans.
version: 1

lidar:
  model: vlp16              # vlp16 | puck-lite | vlp16-hires | ouster
  port: 2368                # the sensor's UDP data port (Ouster: 7502)
  bind_address: 0.0.0.0     # the NUC's address on the sensor's network
  # source_address: 192.168.1.201   # accept datagrams from the sensor only
  # ouster_metadata: os1-128.json   # model: ouster needs the sensor's metadata JSON

imu:
  kind: dronecan            # dronecan | none (none: no IMU is read and its staleness is not checked)
  can_interface: can0
  node_id: 42               # the IMU's DroneCAN node id

mavlink:
  transport: udp            # udp | serial
  udp:
    bind_address: 0.0.0.0
    port: 14540             # PX4's onboard link sends here (mavlink start -u 14580 -o 14540 -m onboard)
    # peer_address: 127.0.0.1   # leave out to learn the autopilot from its first heartbeat
    # peer_port: 14580
  # serial: {device: /dev/ttyACM0, baud: 921600}   # with transport: serial (and no udp)
  sysid: 1                  # the vehicle's system id: the autopilot's own
  compid: 191               # MAV_COMP_ID_ONBOARD_COMPUTER
  autopilot_sysid: 1
  autopilot_compid: 1
  setpoint_rate_hz: 20      # position + yaw setpoints, from start to exit (PX4 needs > 2 Hz)
  camera_compid: 100        # MAV_CMD_IMAGE_START_CAPTURE goes to this component
  heartbeat_timeout_s: 3    # no autopilot heartbeat for this long: HOLD
  on_link_lost: hold        # hold | return (fly home after safety.hold_timeout_s)

loop:
  rate_hz: 50
  priority: 0               # SCHED_FIFO priority 1..99 (needs CAP_SYS_NICE); 0: normal scheduling
  cpu: -1                   # pin the loop to this CPU; -1: no pinning
  lock_memory: true         # mlockall (needs CAP_IPC_LOCK or a large RLIMIT_MEMLOCK; a warning otherwise)

calibration:
  extrinsics_file: ../data/camera.yaml

log_dir: logs               # flight log (MCAP) and captures.csv, one folder per run
mission_file: ../../../deploy/mission.yaml  # or --mission FILE; a simulator mission file (sim/missions) works too
