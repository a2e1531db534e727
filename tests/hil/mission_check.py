#!/usr/bin/env python3
"""Asserts a HIL mission's outcome (issue 11): the bars of `saflip sim run` on the flight that
`saflip sim serve` scored from ground truth, and that saflip-fw's captures.csv has one row per
CAMERA_TRIGGER the simulated camera sent. Usage: mission_check.py OUT_ROOT MISSION.yaml"""
import csv
import json
import os
import re
import sys

out_root, mission_file = sys.argv[1], sys.argv[2]
name = re.search(r"^name:\s*(\S+)", open(mission_file).read(), re.M).group(1)
gamma_h = 0.8
m = re.search(r"gamma_h:\s*([0-9.]+)", open(mission_file).read())
if m:
    gamma_h = float(m.group(1))
d = os.path.join(out_root, name)
metrics = json.load(open(os.path.join(d, "metrics.json")))
serve = json.load(open(os.path.join(d, "serve.json")))
with open(os.path.join(d, "captures.csv")) as f:
    rows = list(csv.DictReader(f))
vd = metrics["viewing_distance_error_m"]
fo = metrics["forward_overlap"]
checks = {
    "vd_error_mean<=0.5": vd["mean"] is not None and vd["mean"] <= 0.5,
    "vd_error_p95<=1.5": vd["p95"] is not None and vd["p95"] <= 1.5,
    "forward_overlap_median~gamma_h": fo["median"] is not None and abs(fo["median"] - gamma_h) <= 0.05,
    "forward_overlap_p5>=0.65": fo["p5"] is not None and fo["p5"] >= 0.65,
    "coverage>=0.9": metrics["coverage"] is not None and metrics["coverage"] >= 0.9,
    "landmarks_in_order": metrics["landmarks_reached"] == metrics["landmarks_total"],
    "returned_home": metrics["returned_home"],
    "final_state_DONE": metrics["final_state"] == "DONE",
    "captures_csv==camera_triggers": len(rows) == serve["mavlink"]["camera_triggers"] > 0,
    "every_capture_acked_and_triggered": all(r["ack"] == "0" and r["trigger_time_s"] != "" for r in rows),
    "firmware_stopped_after_done": serve["fw_stopped"],
}
table = {
    "mission": name,
    "vd_error_mean_m": vd["mean"], "vd_error_p95_m": vd["p95"],
    "forward_overlap_median": fo["median"], "forward_overlap_p5": fo["p5"],
    "coverage": metrics["coverage"],
    "landmarks": "%d/%d" % (metrics["landmarks_reached"], metrics["landmarks_total"]),
    "captures": len(rows), "camera_triggers": serve["mavlink"]["camera_triggers"],
    "final_state": metrics["final_state"], "duration_s": metrics["duration_s"],
    "max_lag_s": serve["max_lag_s"],
}
print("[metrics]", json.dumps(table))
print("[checks]", json.dumps(checks))
sys.exit(0 if all(checks.values()) else 1)
