#!/usr/bin/env python3
"""Asserts a HIL mission's outcome (issue 11) from what `saflip sim serve` scored from ground
truth (metrics.json, serve.json), the firmware's captures.csv and exit code, and the operator's
view (the firmware's STATUSTEXT lines in serve's log).
Usage: mission_check.py CASE OUT_ROOT MISSION.yaml WORK FW_RC SERVE_RC
  full            sim run's bars; captures.csv rows == CAMERA_TRIGGERs; the firmware stops by itself
  lidar_faults    5 % of packets dropped, 1 % duplicated or reordered: completes, drops counted
  imu_stop        the IMU node silent 2 s mid-sweep: stale (imu) HOLD, resumed, completes
  offboard_pause  the operator takes OFFBOARD away 10 s mid-mission: paused, resumed, no landmark skipped
  link_lost       the autopilot's heartbeat stops: HOLD within heartbeat_timeout_s, then it holds
  flood           garbage UDP and CAN: counted and ignored, completes
  sigterm         saflip-fw gets SIGTERM mid-mission: the autopilot holds, the log reads back whole
  sigkill         saflip-fw gets SIGKILL mid-mission: the autopilot holds, the log reads up to its last chunk"""
import csv
import json
import os
import re
import subprocess
import sys

case, out_root, mission_file, work, fw_rc, serve_rc = sys.argv[1:7]
fw_rc, serve_rc = int(fw_rc), int(serve_rc)
text = open(mission_file).read()
name = re.search(r"^name:\s*(\S+)", text, re.M).group(1)
m = re.search(r"gamma_h:\s*([0-9.]+)", text)
gamma_h = float(m.group(1)) if m else 0.8
d = os.path.join(out_root, name)
metrics = json.load(open(os.path.join(d, "metrics.json")))
serve = json.load(open(os.path.join(d, "serve.json")))
with open(os.path.join(d, "captures.csv")) as f:
    rows = list(csv.DictReader(f))
fw_log = open(os.path.join(work, "fw.log")).read()
# The operator's view, in order: "saflip sim serve: <t> s fw: <STATUSTEXT>" and the faults it
# injected, "saflip sim serve: <t> s fault: ...", t in simulated seconds since the start.
serve_log = open(os.path.join(work, "serve.log")).read()
timeline = []
for line in serve_log.splitlines():
    mm = re.match(r"saflip sim serve: ([0-9.]+) s (fw|fault|autopilot): (.*)$", line)
    if mm:
        timeline.append((float(mm.group(1)), mm.group(2) + ": " + mm.group(3)))
texts = [e for _, e in timeline if e.startswith("fw: ")]


def find(needle, start=0):
    for i in range(start, len(timeline)):
        if needle in timeline[i][1]:
            return i
    return -1


def text_index(needle):
    return find(needle)


def in_order(*needles):
    """Every needle found after the previous one in the timeline; returns their times or None."""
    times, i = [], 0
    for n in needles:
        i = find(n, i)
        if i < 0:
            return None
        times.append(timeline[i][0])
        i += 1
    return times


vd = metrics["viewing_distance_error_m"]
fo = metrics["forward_overlap"]
mission_ok = {
    "final_state_DONE": metrics["final_state"] == "DONE",
    "landmarks_in_order": metrics["landmarks_reached"] == metrics["landmarks_total"],
    "returned_home": metrics["returned_home"],
    "captures_csv==camera_triggers": len(rows) == serve["mavlink"]["camera_triggers"] > 0,
    "firmware_exit_0": fw_rc == 0,
    "serve_exit_0": serve_rc == 0,
}
bars = {
    "vd_error_mean<=0.5": vd["mean"] is not None and vd["mean"] <= 0.5,
    "vd_error_p95<=1.5": vd["p95"] is not None and vd["p95"] <= 1.5,
    "forward_overlap_median~gamma_h": fo["median"] is not None and abs(fo["median"] - gamma_h) <= 0.05,
    "forward_overlap_p5>=0.65": fo["p5"] is not None and fo["p5"] >= 0.65,
    "coverage>=0.9": metrics["coverage"] is not None and metrics["coverage"] >= 0.9,
}
m = re.search(r"lidar: \d+ scans \(\d+ partial\), (\d+) packets dropped", fw_log)
fw_lidar_drops = int(m.group(1)) if m else -1
checks = {}
if case == "full":
    checks.update(mission_ok)
    checks.update(bars)
    checks["every_capture_acked_and_triggered"] = all(r["ack"] == "0" and r["trigger_time_s"] != "" for r in rows)
    checks["firmware_stopped_after_done"] = serve["fw_stopped"]
elif case == "lidar_faults":
    checks.update(mission_ok)
    checks["drops_injected"] = serve["faults"]["lidar_dropped"] > 0
    checks["duplicates_or_reorders_injected"] = serve["faults"]["lidar_duplicated"] + serve["faults"]["lidar_reordered"] > 0
    checks["firmware_counted_drops"] = fw_lidar_drops > 0
elif case == "imu_stop":
    checks.update(mission_ok)
    checks["imu_withheld"] = serve["faults"]["imu_frames_withheld"] > 0
    checks["stale_imu_hold_then_resumed"] = in_order("fault: the IMU node stops", "HOLD: stale sensor (imu)",
                                                     "fault: the IMU node is back", "resumed") is not None
elif case == "offboard_pause":
    checks.update(mission_ok)
    checks["paused_then_in_control_again"] = in_order("fault: the operator switches out", "not in offboard/guided: paused",
                                                      "fault: the operator hands control back",
                                                      "in control: mission runs") is not None
    checks["captures_acked"] = all(r["ack"] == "0" for r in rows)
elif case == "link_lost":
    # The firmware holds within heartbeat_timeout_s (3 s) of the last heartbeat, then keeps holding
    # (on_link_lost: hold); it is stopped with SIGTERM afterwards (exit 0).
    t = in_order("fault: the autopilot's heartbeat stops", "autopilot heartbeat lost: HOLD")
    checks["hold_announced_after_the_stop"] = t is not None
    # heartbeat_timeout_s 3 after the last heartbeat (<= 1 s before the stop), the text within
    # one more second (the operator texts' rate limit)
    checks["hold_within_heartbeat_timeout"] = t is not None and t[1] - t[0] <= 3.0 + 1.0
    checks["kept_holding_no_return"] = find("autopilot lost: RETURN") < 0 and metrics["final_state"] != "DONE"
    checks["firmware_exit_0_on_sigterm"] = fw_rc == 0
    mm = re.search(r"(\d+) heartbeat losses", fw_log)
    checks["link_loss_counted"] = mm is not None and int(mm.group(1)) >= 1
elif case in ("sigterm", "sigkill"):
    # saflip-fw signalled mid-mission: the autopilot holds once the setpoints stop (its loss
    # timeout); the flight log reads back with @mcap/core: whole after SIGTERM, up to its last
    # chunk after SIGKILL.
    checks["signal_sent"] = fw_rc == (0 if case == "sigterm" else 137)
    checks["autopilot_held_on_setpoint_loss"] = serve["mavlink"]["offboard_losses"] >= 1 and find(
        "autopilot: mode AUTO_LOITER") >= 0
    checks["not_done"] = metrics["final_state"] != "DONE"
    reader_dir = os.environ["SAFLIP_MCAP_READER_DIR"]
    script = "read_mcap.cjs" if case == "sigterm" else "read_stream.cjs"
    r = subprocess.run([os.environ["SAFLIP_NODE"], os.path.join(reader_dir, script), os.path.join(d, "fw_flight.mcap")],
                       capture_output=True, text=True)
    print("[mcap]", script, "exit", r.returncode, r.stdout[:300], r.stderr[-300:])
    checks["flight_log_reads_back"] = r.returncode == 0
    if r.returncode == 0:
        got = json.loads(r.stdout)
        if case == "sigterm":
            checks["log_complete_with_summary"] = got["statistics"] is not None and got["streamMessages"] > 0
        else:
            checks["log_reads_up_to_last_chunk"] = len(got["messages"]) > 0
            checks["log_was_cut_by_the_kill"] = not got["done"]
    if case == "sigterm":
        checks["hold_said_at_stop"] = "stopped by a signal" in fw_log
elif case == "flood":
    checks.update(mission_ok)
    checks["serve_counted_garbage"] = serve["mavlink"]["garbage_bytes"] + serve["mavlink"]["dropped"] > 0
    checks["firmware_counted_lidar_garbage"] = fw_lidar_drops > 0
else:
    print("mission_check: unknown case", case)
    sys.exit(2)
table = {
    "case": case, "mission": name,
    "vd_error_mean_m": vd["mean"], "vd_error_p95_m": vd["p95"],
    "forward_overlap_median": fo["median"], "forward_overlap_p5": fo["p5"],
    "coverage": metrics["coverage"],
    "landmarks": "%d/%d" % (metrics["landmarks_reached"], metrics["landmarks_total"]),
    "captures": len(rows), "camera_triggers": serve["mavlink"]["camera_triggers"],
    "final_state": metrics["final_state"], "duration_s": metrics["duration_s"],
    "fw_lidar_drops": fw_lidar_drops, "max_lag_s": serve["max_lag_s"],
}
print("[metrics]", json.dumps(table))
print("[checks]", json.dumps(checks))
sys.exit(0 if all(checks.values()) else 1)
