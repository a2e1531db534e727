#!/usr/bin/env node
// A fake autopilot at the MAVLink link, built on node-mavlink (the independent peer): it plays PX4
// or ArduPilot over UDP against a companion (saflip-fw, or MavlinkAutopilot in a test), records
// every frame it receives, and takes commands on stdin. It is what a HIL or end-to-end test runs
// where no PX4 / ArduPilot SITL can be installed.
//
// Run (node-mavlink installed by the ctest fixture `mavlink_peer`):
//   NODE_PATH=<build>/tests/mavlink/peer/node_modules node fake_autopilot.cjs --target 127.0.0.1:14540 \
//       [--autopilot px4|ardupilot] [--bind 127.0.0.1:0] [--record frames.jsonl] [--mode NAME]
//       [--disarmed] [--sysid 1] [--compid 1] [--pose N,E,D,YAW_DEG] [--pose-hz 50]
//       [--heartbeat-hz 1] [--speed 3] [--offboard-loss-s 1] [--no-camera] [--key HEX64]
//
// What it sends (from sysid/compid, default 1/1, to --target):
//   HEARTBEAT at --heartbeat-hz: type 2 (quadrotor); PX4: autopilot 12, custom_mode = main_mode
//     << 16 | sub_mode << 24, base_mode 157 armed / 29 disarmed; ArduPilot: autopilot 3,
//     custom_mode = copter mode number, base_mode 217 armed / 89 disarmed.
//   PX4: ODOMETRY at --pose-hz (frame LOCAL_NED, child BODY_FRD, q body->NED, velocity in body
//     FRD, covariances unknown, reset_counter, estimator_type 6, quality 100).
//   ArduPilot: LOCAL_POSITION_NED + ATTITUDE_QUATERNION at --pose-hz, same time_boot_ms.
//   TIMESYNC answers to requests (tc1 = its clock in ns, ts1 echoed).
//   Camera (component 100, unless --no-camera): on COMMAND_LONG MAV_CMD_IMAGE_START_CAPTURE (2000)
//     to component 100 (or 0): COMMAND_ACK (ACCEPTED) and CAMERA_TRIGGER (seq = param4).
// How it flies: while armed and in OFFBOARD (PX4) or GUIDED (ArduPilot) it moves toward the newest
//   SET_POSITION_TARGET_LOCAL_NED position (LOCAL_NED, positions used only when the type_mask's
//   position bits are clear) at up to --speed m/s and turns to its yaw at up to 90 deg/s; in any
//   other mode it hovers where it is. PX4 rules: `mode offboard` is refused unless setpoints have
//   arrived in the last second (PX4 needs the stream before the switch); in OFFBOARD, no setpoint
//   for --offboard-loss-s switches it to HOLD (event offboard_lost; when started in OFFBOARD the
//   companion has that long from the start to begin streaming).
// Modes: PX4 manual, altitude, position, offboard, hold, mission, rtl, land;
//   ArduPilot stabilize, althold, auto, guided, loiter, rtl, land, brake.
//   Default: px4 offboard, ardupilot guided (the companion in control from the start).
//
// stdin, one command per line:
//   mode NAME | arm | disarm | heartbeat stop | heartbeat start | pose N E D YAW_DEG
//   reset (reset_counter + 1: an estimator reset) | jump DN DE DD (position jumps, counter kept)
//   status | quit
// stdout, one JSON object per line: {"event":"ready","port":P,"autopilot":...} once bound, then
//   {"event":"ok","command":...} or {"event":"error","message":...} per command,
//   {"event":"mode","mode":...,"custom_mode":...}, {"event":"mode_rejected","mode":...,"reason":...},
//   {"event":"offboard_lost"}, {"event":"status",...} (mode, armed, pose, setpoints received).
// --record FILE: every frame received, one JSON object per line: {"t_ms" (since start),
//   "src", "msgid", "name", "sysid", "compid", "seq", "len", "signed", "signature_ok", "fields"
//   (snake_case, as mavlink_json.cjs writes them)}. Frames failing node-mavlink's CRC check are
//   not recorded (counted in status as "invalid").
// Exit: 0 on `quit`, end of stdin, SIGINT or SIGTERM; 2 on a bad flag (message names it).
"use strict";
const dgram = require("dgram");
const fs = require("fs");
const readline = require("readline");
const m = require("./mavlink_json.cjs");

const { minimal, common } = m.mavlink;

const PX4_MODES = {
  manual: [1, 0],
  altitude: [2, 0],
  position: [3, 0],
  mission: [4, 4],
  hold: [4, 3],
  rtl: [4, 5],
  land: [4, 6],
  offboard: [6, 0],
};
const ARDUPILOT_MODES = { stabilize: 0, althold: 2, auto: 3, guided: 4, loiter: 5, rtl: 6, land: 9, brake: 17 };

function fail(message) {
  process.stderr.write(`fake_autopilot: ${message}\n`);
  process.exit(2);
}

function parseArgs(argv) {
  const o = {
    target: null,
    autopilot: "px4",
    bind: "127.0.0.1:0",
    record: null,
    mode: null,
    armed: true,
    sysid: 1,
    compid: 1,
    pose: [0, 0, -10, 0],
    poseHz: 50,
    heartbeatHz: 1,
    speed: 3,
    offboardLossS: 1,
    camera: true,
    key: null,
  };
  const need = (i, flag) => {
    if (i + 1 >= argv.length) fail(`${flag}: expected a value`);
    return argv[i + 1];
  };
  const num = (v, flag, min = -Infinity) => {
    const x = Number(v);
    if (!Number.isFinite(x) || x < min) fail(`${flag}: expected a number >= ${min}, got "${v}"`);
    return x;
  };
  const hostPort = (v, flag) => {
    const mm = /^(\d+\.\d+\.\d+\.\d+):(\d+)$/.exec(v);
    if (!mm || Number(mm[2]) > 65535) fail(`${flag}: expected IPV4:PORT, got "${v}"`);
    return { host: mm[1], port: Number(mm[2]) };
  };
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    switch (a) {
      case "--target": o.target = hostPort(need(i, a), a); i++; break;
      case "--bind": o.bind = need(i, a); hostPort(o.bind, a); i++; break;
      case "--autopilot": o.autopilot = need(i, a); i++; break;
      case "--record": o.record = need(i, a); i++; break;
      case "--mode": o.mode = need(i, a); i++; break;
      case "--disarmed": o.armed = false; break;
      case "--sysid": o.sysid = num(need(i, a), a, 1); i++; break;
      case "--compid": o.compid = num(need(i, a), a, 1); i++; break;
      case "--pose": {
        const p = need(i, a).split(",").map((x) => num(x, a));
        if (p.length !== 4) fail(`${a}: expected N,E,D,YAW_DEG`);
        o.pose = p;
        i++;
        break;
      }
      case "--pose-hz": o.poseHz = num(need(i, a), a, 0.1); i++; break;
      case "--heartbeat-hz": o.heartbeatHz = num(need(i, a), a, 0.1); i++; break;
      case "--speed": o.speed = num(need(i, a), a, 0); i++; break;
      case "--offboard-loss-s": o.offboardLossS = num(need(i, a), a, 0); i++; break;
      case "--no-camera": o.camera = false; break;
      case "--key":
        try { o.key = m.keyFromHex(need(i, a)); } catch (e) { fail(`--key: expected 64 hex digits`); }
        i++;
        break;
      default: fail(`unknown flag "${a}"`);
    }
  }
  if (!o.target) fail("--target: required (the companion's IPV4:PORT)");
  if (o.autopilot !== "px4" && o.autopilot !== "ardupilot") fail(`--autopilot: expected px4 or ardupilot, got "${o.autopilot}"`);
  o.mode = o.mode || (o.autopilot === "px4" ? "offboard" : "guided");
  if (!(o.mode in (o.autopilot === "px4" ? PX4_MODES : ARDUPILOT_MODES))) fail(`--mode: unknown ${o.autopilot} mode "${o.mode}"`);
  return o;
}

const opt = parseArgs(process.argv.slice(2));
const px4 = opt.autopilot === "px4";
const t0 = process.hrtime.bigint();
const nowNs = () => process.hrtime.bigint() - t0;
const nowMs = () => Number(nowNs()) / 1e6;
const say = (obj) => process.stdout.write(JSON.stringify(obj) + "\n");

const state = {
  mode: opt.mode,
  armed: opt.armed,
  heartbeat: true,
  p: opt.pose.slice(0, 3), // NED, m
  yaw: (opt.pose[3] * Math.PI) / 180, // NED heading, rad
  v: [0, 0, 0], // NED, m/s
  target: null, // {p: [n, e, d], yaw}
  // Started in OFFBOARD: as if the stream had just begun, so the companion has --offboard-loss-s
  // to start streaming before the loss rule applies.
  lastSetpointMs: 0,
  setpoints: 0,
  resetCounter: 0,
  seq: 0,
  cameraSeq: 0,
  invalid: 0,
};

const customMode = () => {
  if (px4) {
    const [main, sub] = PX4_MODES[state.mode];
    return ((main << 16) | (sub << 24)) >>> 0;
  }
  return ARDUPILOT_MODES[state.mode];
};
const inControl = () => state.armed && state.mode === (px4 ? "offboard" : "guided");

const sock = dgram.createSocket("udp4");
const record = opt.record ? fs.openSync(opt.record, "w") : null;

function send(msg, compid = opt.compid) {
  const buf = m.serialize(msg, { sysid: opt.sysid, compid, seq: state.seq++, key: opt.key });
  sock.send(buf, opt.target.port, opt.target.host);
}

function heartbeat() {
  if (!state.heartbeat) return;
  const hb = new minimal.Heartbeat();
  hb.type = 2;
  hb.autopilot = px4 ? 12 : 3;
  hb.baseMode = px4 ? (state.armed ? 157 : 29) : state.armed ? 217 : 89;
  hb.customMode = customMode();
  hb.systemStatus = state.armed ? 4 : 3;
  hb.mavlinkVersion = 3;
  send(hb);
}

function quatNed(yaw) {
  return [Math.cos(yaw / 2), 0, 0, Math.sin(yaw / 2)];
}

function wrapPi(a) {
  while (a > Math.PI) a -= 2 * Math.PI;
  while (a < -Math.PI) a += 2 * Math.PI;
  return a;
}

function fly(dt) {
  if (px4 && state.mode === "offboard" && nowMs() - state.lastSetpointMs > opt.offboardLossS * 1000) {
    state.mode = "hold";
    say({ event: "offboard_lost", t_ms: nowMs() });
    say({ event: "mode", mode: state.mode, custom_mode: customMode() });
  }
  state.v = [0, 0, 0];
  if (!inControl() || !state.target) return;
  const d = state.target.p.map((x, i) => x - state.p[i]);
  const dist = Math.hypot(...d);
  const step = Math.min(dist, opt.speed * dt);
  if (dist > 1e-9) {
    for (let i = 0; i < 3; i++) {
      state.p[i] += (d[i] / dist) * step;
      state.v[i] = (d[i] / dist) * (step / dt);
    }
  }
  if (state.target.yaw !== null) {
    const dy = wrapPi(state.target.yaw - state.yaw);
    const maxTurn = (Math.PI / 2) * dt;
    state.yaw = wrapPi(state.yaw + Math.max(-maxTurn, Math.min(maxTurn, dy)));
  }
}

function sendPose() {
  const q = quatNed(state.yaw);
  const tBootMs = Math.floor(nowMs());
  if (px4) {
    const o = new common.Odometry();
    o.timeUsec = nowNs() / 1000n;
    o.frameId = 1;
    o.childFrameId = 12;
    [o.x, o.y, o.z] = state.p;
    o.q = q;
    // velocity in body FRD: rotate NED by -yaw
    const c = Math.cos(state.yaw);
    const s = Math.sin(state.yaw);
    o.vx = c * state.v[0] + s * state.v[1];
    o.vy = -s * state.v[0] + c * state.v[1];
    o.vz = state.v[2];
    o.rollspeed = 0;
    o.pitchspeed = 0;
    o.yawspeed = 0;
    o.poseCovariance = [NaN, ...new Array(20).fill(0)];
    o.velocityCovariance = [NaN, ...new Array(20).fill(0)];
    o.resetCounter = state.resetCounter & 255;
    o.estimatorType = 6;
    o.quality = 100;
    send(o);
  } else {
    const lp = new common.LocalPositionNed();
    lp.timeBootMs = tBootMs;
    [lp.x, lp.y, lp.z] = state.p;
    [lp.vx, lp.vy, lp.vz] = state.v;
    send(lp);
    const aq = new common.AttitudeQuaternion();
    aq.timeBootMs = tBootMs;
    [aq.q1, aq.q2, aq.q3, aq.q4] = q;
    aq.rollspeed = 0;
    aq.pitchspeed = 0;
    aq.yawspeed = 0;
    aq.reprOffsetQ = [0, 0, 0, 0];
    send(aq);
  }
}

function onPacket(p, src) {
  if (!p.clazz) return;
  const fields = m.toJson(p.clazz, p.data);
  if (record !== null) {
    fs.writeSync(
      record,
      JSON.stringify({
        t_ms: nowMs(),
        src,
        msgid: p.header.msgid,
        name: p.clazz.MSG_NAME,
        sysid: p.header.sysid,
        compid: p.header.compid,
        seq: p.header.seq,
        len: p.header.payloadLength,
        signed: p.signed,
        signature_ok: p.signatureOk,
        fields,
      }) + "\n",
    );
  }
  const d = p.data;
  switch (p.header.msgid) {
    case common.SetPositionTargetLocalNed.MSG_ID: {
      if (d.targetSystem !== 0 && d.targetSystem !== opt.sysid) break;
      state.setpoints++;
      state.lastSetpointMs = nowMs();
      const usePosition = (d.typeMask & 0x7) === 0 && d.coordinateFrame === 1;
      const useYaw = (d.typeMask & 0x400) === 0;
      if (usePosition) state.target = { p: [d.x, d.y, d.z], yaw: useYaw ? d.yaw : null };
      break;
    }
    case common.CommandLong.MSG_ID: {
      if (d.command === 2000 && opt.camera && (d.targetComponent === 100 || d.targetComponent === 0)) {
        const ack = new common.CommandAck();
        ack.command = 2000;
        ack.result = 0;
        ack.progress = 0;
        ack.resultParam2 = 0;
        ack.targetSystem = p.header.sysid;
        ack.targetComponent = p.header.compid;
        send(ack, 100);
        const trig = new common.CameraTrigger();
        trig.timeUsec = nowNs() / 1000n;
        trig.seq = Math.round(d._param4 !== undefined ? d._param4 : d.param4) >>> 0;
        send(trig, 100);
      }
      break;
    }
    case common.TimeSync.MSG_ID: {
      if (d.tc1 === 0n) {
        const r = new common.TimeSync();
        r.tc1 = nowNs();
        r.ts1 = d.ts1;
        r.targetSystem = p.header.sysid;
        r.targetComponent = p.header.compid;
        send(r);
      }
      break;
    }
    default:
      break;
  }
}

let lastSrc = "";
const reader = m.packetReader(opt.key, (p) => onPacket(p, lastSrc));
reader.splitter.onCrcError = () => state.invalid++;
sock.on("message", (buf, rinfo) => {
  lastSrc = `${rinfo.address}:${rinfo.port}`;
  reader.write(buf);
});

function status() {
  say({
    event: "status",
    autopilot: opt.autopilot,
    mode: state.mode,
    custom_mode: customMode(),
    armed: state.armed,
    heartbeat: state.heartbeat,
    in_control: inControl(),
    p_ned: state.p,
    yaw_ned_deg: (state.yaw * 180) / Math.PI,
    setpoints: state.setpoints,
    reset_counter: state.resetCounter,
    invalid: reader.splitter.invalidPackages,
  });
}

function command(line) {
  const w = line.trim().split(/\s+/);
  if (w[0] === "") return;
  const modes = px4 ? PX4_MODES : ARDUPILOT_MODES;
  switch (w[0]) {
    case "mode":
      if (!(w[1] in modes)) return say({ event: "error", message: `unknown ${opt.autopilot} mode "${w[1]}"` });
      if (px4 && w[1] === "offboard" && nowMs() - state.lastSetpointMs > 1000) {
        return say({ event: "mode_rejected", mode: w[1], reason: "no setpoint stream in the last second" });
      }
      state.mode = w[1];
      say({ event: "mode", mode: state.mode, custom_mode: customMode() });
      heartbeat(); // an autopilot announces a mode change at once
      break;
    case "arm":
    case "disarm":
      state.armed = w[0] === "arm";
      heartbeat();
      break;
    case "heartbeat":
      if (w[1] !== "stop" && w[1] !== "start") return say({ event: "error", message: "heartbeat stop|start" });
      state.heartbeat = w[1] === "start";
      break;
    case "pose": {
      const v = w.slice(1).map(Number);
      if (v.length !== 4 || !v.every(Number.isFinite)) return say({ event: "error", message: "pose N E D YAW_DEG" });
      state.p = v.slice(0, 3);
      state.yaw = (v[3] * Math.PI) / 180;
      break;
    }
    case "reset":
      state.resetCounter++;
      break;
    case "jump": {
      const v = w.slice(1).map(Number);
      if (v.length !== 3 || !v.every(Number.isFinite)) return say({ event: "error", message: "jump DN DE DD" });
      state.p = state.p.map((x, i) => x + v[i]);
      break;
    }
    case "status":
      return status();
    case "quit":
      return shutdown();
    default:
      return say({ event: "error", message: `unknown command "${w[0]}"` });
  }
  say({ event: "ok", command: line.trim() });
}

let timers = [];
function shutdown() {
  for (const t of timers) clearInterval(t);
  if (record !== null) fs.closeSync(record);
  sock.close();
  process.exit(0);
}
process.on("SIGINT", shutdown);
process.on("SIGTERM", shutdown);

const [bindHost, bindPort] = opt.bind.split(":");
sock.on("error", (e) => fail(`--bind ${opt.bind}: ${e.message}`));
sock.bind(Number(bindPort), bindHost, () => {
  say({ event: "ready", port: sock.address().port, autopilot: opt.autopilot, mode: state.mode });
  heartbeat();
  let last = nowMs();
  timers.push(setInterval(heartbeat, 1000 / opt.heartbeatHz));
  timers.push(
    setInterval(() => {
      const t = nowMs();
      fly((t - last) / 1000);
      last = t;
      sendPose();
    }, 1000 / opt.poseHz),
  );
  const rl = readline.createInterface({ input: process.stdin });
  rl.on("line", command);
  rl.on("close", shutdown);
});
