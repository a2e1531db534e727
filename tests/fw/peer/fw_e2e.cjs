// saflip-fw end to end (issue 10, "Done when"): node-mavlink plays PX4 or ArduPilot at the link
// against the real saflip-fw process on loopback, with a VLP-16 on loopback (fw_lidar_feeder)
// that sees a wall from the pose this fake autopilot reports.
//
//   node fw_e2e.cjs --kind px4|ardupilot --fw SAFLIP_FW --feeder FW_LIDAR_FEEDER --work DIR
//
// Timeline (s after saflip-fw starts): armed but not in the companion's mode until 4, OFFBOARD /
// GUIDED until 11, position / loiter mode (the pilot moves the vehicle) until 14, control again
// until 18, then the autopilot's heartbeat stops; SIGTERM at 24. It checks what saflip-fw sends:
// HEARTBEAT at 1 Hz as an onboard controller (type 18, autopilot 8, compid 191); setpoints at the
// configured 20 Hz with type_mask 0x09F8 in LOCAL_NED and yaw in NED; a hold at the current pose
// while not in control and a mission that moves when in control; "paused" / "in control" /
// "heartbeat lost" STATUSTEXTs; image requests to the camera, answered; exit code 0 on SIGTERM
// with the flight log and captures.csv written. Prints one line per check; exit 1 on a failure.
'use strict';
const dgram = require('dgram');
const fs = require('fs');
const path = require('path');
const { spawn } = require('child_process');
const { PassThrough } = require('stream');
const { MavLinkProtocolV2, MavLinkPacketSplitter, MavLinkPacketParser, minimal, common } = require('node-mavlink');

const args = {};
for (let i = 2; i + 1 < process.argv.length; i += 2) args[process.argv[i].replace(/^--/, '')] = process.argv[i + 1];
const kind = args.kind;
if (!['px4', 'ardupilot'].includes(kind) || !args.fw || !args.feeder || !args.work) {
  console.error('usage: node fw_e2e.cjs --kind px4|ardupilot --fw SAFLIP_FW --feeder FEEDER --work DIR');
  process.exit(2);
}
const REGISTRY = { ...minimal.REGISTRY, ...common.REGISTRY };
const TYPE_MASK_POSITION_YAW = 0x09f8;

function freePort() {
  return new Promise((resolve) => {
    const s = dgram.createSocket('udp4');
    s.bind(0, '127.0.0.1', () => { const p = s.address().port; s.close(() => resolve(p)); });
  });
}
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const wrapPi = (a) => Math.atan2(Math.sin(a), Math.cos(a));

async function main() {
  fs.rmSync(args.work, { recursive: true, force: true });
  fs.mkdirSync(args.work, { recursive: true });
  const [lidarPort, posePort, fwPort] = [await freePort(), await freePort(), await freePort()];
  const logDir = path.join(args.work, 'logs');
  const config = path.join(args.work, 'saflip.yaml');
  fs.writeFileSync(config, [
    'version: 1',
    `lidar: {model: vlp16, port: ${lidarPort}, bind_address: 127.0.0.1}`,
    'imu: {kind: none}',
    `mavlink: {transport: udp, udp: {bind_address: 127.0.0.1, port: ${fwPort}}, setpoint_rate_hz: 20,`,
    '          heartbeat_timeout_s: 3, on_link_lost: hold}',
    'loop: {rate_hz: 50, lock_memory: false}',
    `log_dir: ${logDir}`,
    'waypoints: [[25, 0, 10], [25, 30, 10]]',
    '',
  ].join('\n'));

  // The vehicle, NED. Starts 10 m up facing east (ENU yaw 0 = NED yaw pi/2), the wall 25 m east.
  const v = { n: 0, e: 0, d: -10, yaw: Math.PI / 2 };
  let armed = true; let control = false; let beating = true; let pilotMoving = false;
  let target = null; // newest setpoint
  const rec = { hb: [], sp: [], text: [], cam: [] };

  const sock = dgram.createSocket('udp4');
  await new Promise((r) => sock.bind(0, '127.0.0.1', r));
  const proto = new MavLinkProtocolV2(1, 1);
  const camProto = new MavLinkProtocolV2(1, 100);
  let seq = 0; let camSeq = 0;
  const send = (msg, p = proto) => {
    const buf = p.serialize(msg, (p === proto ? seq++ : camSeq++) & 255);
    sock.send(buf, fwPort, '127.0.0.1');
  };
  const rx = new PassThrough();
  sock.on('message', (m) => rx.write(m));
  const t0 = Date.now();
  const now = () => (Date.now() - t0) / 1000;
  rx.pipe(new MavLinkPacketSplitter()).pipe(new MavLinkPacketParser()).on('data', (packet) => {
    const clazz = REGISTRY[packet.header.msgid];
    if (!clazz) return;
    const d = packet.protocol.data(packet.payload, clazz);
    const t = now();
    if (packet.header.msgid === minimal.Heartbeat.MSG_ID) {
      rec.hb.push({ t, type: d.type, autopilot: d.autopilot, compid: packet.header.compid, status: d.systemStatus });
    } else if (packet.header.msgid === common.SetPositionTargetLocalNed.MSG_ID) {
      rec.sp.push({ t, mask: d.typeMask, frame: d.coordinateFrame, n: d.x, e: d.y, d: d.z, yaw: d.yaw,
                    vn: v.n, ve: v.e, vd: v.d, vyaw: v.yaw });
      target = d;
    } else if (packet.header.msgid === common.StatusText.MSG_ID) {
      rec.text.push({ t, severity: d.severity, text: String(d.text).replace(/\0.*$/, '') });
    } else if (packet.header.msgid === common.CommandLong.MSG_ID && d.command === 2000) {
      rec.cam.push({ t, target: d.targetComponent, seq: d._param4 });
      const ack = new common.CommandAck();
      ack.command = 2000; ack.result = 0; ack.targetSystem = 1; ack.targetComponent = 191;
      send(ack, camProto);
      const trig = new common.CameraTrigger();
      trig.timeUsec = BigInt(Date.now()) * 1000n; trig.seq = rec.cam.length;
      send(trig, camProto);
    }
  });

  const feeder = spawn(args.feeder, ['--port', String(lidarPort), '--pose-port', String(posePort)], { stdio: 'inherit' });
  const fwErr = [];
  const fw = spawn(args.fw, ['--config', config], { stdio: ['ignore', 'inherit', 'pipe'] });
  fw.stderr.on('data', (b) => { fwErr.push(b.toString()); process.stderr.write(b); });
  const fwExit = new Promise((r) => fw.on('exit', (code, sig) => r({ code, sig })));

  const heartbeat = () => {
    const hb = new minimal.Heartbeat();
    hb.type = 2; // quadrotor
    hb.autopilot = kind === 'px4' ? 12 : 3;
    hb.baseMode = 1 | (armed ? 128 : 0);
    if (kind === 'px4') hb.customMode = (control ? 6 : 3) << 16; // OFFBOARD : POSCTL
    else hb.customMode = control ? 4 : 5; // GUIDED : LOITER
    hb.systemStatus = 4; hb.mavlinkVersion = 3;
    send(hb);
  };
  const pose = (tBootMs) => {
    const q = [Math.cos(v.yaw / 2), 0, 0, Math.sin(v.yaw / 2)];
    if (kind === 'px4') {
      const o = new common.Odometry();
      o.timeUsec = BigInt(tBootMs) * 1000n; o.frameId = 1; o.childFrameId = 12;
      o.x = v.n; o.y = v.e; o.z = v.d; o.q = q; o.vx = 0; o.vy = 0; o.vz = 0;
      o.rollspeed = 0; o.pitchspeed = 0; o.yawspeed = 0;
      o.poseCovariance = new Array(21).fill(0); o.poseCovariance[0] = NaN;
      o.velocityCovariance = new Array(21).fill(0); o.velocityCovariance[0] = NaN;
      o.resetCounter = 0; o.estimatorType = 0; o.quality = 100;
      send(o);
    } else {
      const l = new common.LocalPositionNed();
      l.timeBootMs = tBootMs; l.x = v.n; l.y = v.e; l.z = v.d; l.vx = 0; l.vy = 0; l.vz = 0;
      const a = new common.AttitudeQuaternion();
      a.timeBootMs = tBootMs; a.q1 = q[0]; a.q2 = q[1]; a.q3 = q[2]; a.q4 = q[3];
      a.rollspeed = 0; a.pitchspeed = 0; a.yawspeed = 0; a.reprOffsetQ = [0, 0, 0, 0];
      send(l); send(a);
    }
    const posLine = `${v.e} ${v.n} ${-v.d} ${wrapPi(Math.PI / 2 - v.yaw)}`;
    sock.send(Buffer.from(posLine), posePort, '127.0.0.1');
  };

  // 30 Hz: fly (OFFBOARD / GUIDED: toward the setpoint at 4 m/s and 60 deg/s), report the pose.
  const dt = 1 / 30;
  const tick = setInterval(() => {
    if (control && target) {
      const dn = target.x - v.n; const de = target.y - v.e; const dd = target.z - v.d;
      const dist = Math.hypot(dn, de, dd); const step = Math.min(dist, 4 * dt);
      if (dist > 1e-9) { v.n += dn / dist * step; v.e += de / dist * step; v.d += dd / dist * step; }
      const dy = wrapPi(target.yaw - v.yaw); const ys = Math.min(Math.abs(dy), Math.PI / 3 * dt);
      v.yaw = wrapPi(v.yaw + Math.sign(dy) * ys);
    } else if (pilotMoving) {
      v.e -= 1 * dt; // the pilot backs away from the wall at 1 m/s
    }
    pose(Date.now() - t0);
  }, 1000 * dt);
  let lastBeat = 0;
  const hbTimer = setInterval(() => { if (beating) { heartbeat(); lastBeat = now(); } }, 1000);
  heartbeat();

  // The timeline is absolute (seconds after t0), so the checks' windows match what was done.
  const until = (t) => sleep(Math.max(0, t * 1000 - (Date.now() - t0)));
  await until(4); control = true; heartbeat();
  const atHandover = { ...v };
  await until(11); control = false; pilotMoving = true; heartbeat();
  await until(14); pilotMoving = false; control = true; heartbeat();
  await until(18); beating = false;
  await until(24);
  fw.kill('SIGTERM');
  const exit = await Promise.race([fwExit, sleep(8000).then(() => ({ code: 'timeout' }))]);
  clearInterval(tick); clearInterval(hbTimer);
  feeder.kill('SIGTERM');
  await sleep(200);
  sock.close();

  // ---- checks -------------------------------------------------------------------------------
  let failures = 0;
  const check = (ok, what) => { console.log(`${ok ? 'ok  ' : 'FAIL'} ${kind}: ${what}`); if (!ok) failures += 1; };
  const within = (a, b) => (x) => x.t >= a && x.t < b;
  const isHold = (s, tol) => Math.hypot(s.n - s.vn, s.e - s.ve, s.d - s.vd) < tol && Math.abs(wrapPi(s.yaw - s.vyaw)) < 0.02;
  const said = (re, a, b, sev) => rec.text.some((x) => x.t >= a && x.t < b && re.test(x.text) && (sev === undefined || x.severity === sev));

  const hb = rec.hb.filter(within(0, 18));
  check(hb.length >= 14 && hb.every((h) => h.type === 18 && h.autopilot === 8 && h.compid === 191),
    `HEARTBEATs as an onboard controller (type 18, autopilot 8, compid 191): ${hb.length} in 18 s`);
  const gaps = hb.slice(1).map((h, i) => h.t - hb[i].t).sort((a, b) => a - b);
  const gap = gaps[Math.floor(gaps.length / 2)];
  check(gap > 0.9 && gap < 1.1, `HEARTBEAT at 1 Hz: median interval ${gap && gap.toFixed(3)} s`);
  const sp = rec.sp.filter(within(2, 18));
  const rate = sp.length / 16;
  check(rate > 17 && rate < 23, `setpoints at the configured 20 Hz: ${rate.toFixed(1)} Hz`);
  check(rec.sp.length > 0 && rec.sp.every((s) => s.mask === TYPE_MASK_POSITION_YAW && s.frame === 1),
    `every setpoint LOCAL_NED with type_mask 0x09F8 (${rec.sp.length})`);
  const before = rec.sp.filter(within(1, 3.9));
  check(before.length > 0 && before.every((s) => isHold(s, 0.05)),
    'before OFFBOARD/GUIDED: a hold at the current pose, yaw in NED (east-facing vehicle: yaw pi/2)');
  check(before.length > 0 && Math.abs(before[before.length - 1].yaw - Math.PI / 2) < 0.02,
    `hold yaw converted ENU -> NED: ${before.length && before[before.length - 1].yaw.toFixed(3)} rad`);
  check(said(/waiting for control/, 0, 4), 'STATUSTEXT: waiting for control');
  const flying = rec.sp.filter(within(4, 11));
  const moved = flying.some((s) => Math.hypot(s.n - atHandover.n, s.e - atHandover.e, s.d - atHandover.d) > 1.0);
  check(moved, 'in OFFBOARD/GUIDED the mission runs: setpoints leave the handover pose');
  check(said(/in control/, 4, 5.5), 'STATUSTEXT: in control');
  check(rec.cam.length > 0 && rec.cam.every((c) => c.target === 100), `image requests to the camera (compid 100): ${rec.cam.length}`);
  const paused = rec.sp.filter(within(11.3, 13.8));
  // The pilot moves it 3 m at 1 m/s: the hold follows within the link's latency (0.4 m = 0.4 s).
  check(paused.length > 35 && paused.every((s) => isHold(s, 0.4)) && Math.abs(paused[paused.length - 1].e - paused[0].e) > 1.5,
    'outside OFFBOARD/GUIDED: the mission pauses, holding at the current pose while the pilot moves it');
  check(said(/paused/, 11, 12), 'STATUSTEXT: paused');
  const resumed = rec.sp.filter(within(14.5, 18));
  check(said(/in control/, 14, 15) && resumed.some((s) => !isHold(s, 0.3)), 'control back: the mission resumes');
  const landmarks = rec.text.filter((x) => /landmark reached/.test(x.text)).map((x) => Number((x.text.match(/(\d+)$/) || [])[1]));
  check(landmarks.every((n, i) => i === 0 || n === landmarks[i - 1] + 1), `landmarks in order: [${landmarks}]`);
  const lost = rec.text.find((x) => x.t >= 18 && /heartbeat lost/.test(x.text));
  const lostAfter = lost ? lost.t - lastBeat : NaN;
  check(lost !== undefined && lost.severity === 2 && lostAfter > 2.9 && lostAfter < 3.6,
    `autopilot heartbeat stopped: CRITICAL "heartbeat lost" ${lostAfter.toFixed(2)} s after its last one (timeout 3 s)`);
  const held = rec.sp.filter(within(lost ? lost.t + 0.2 : 99, 24));
  check(held.length > 20 && held.every((s) => isHold(s, 0.1)), 'after the heartbeat stops: HOLD at the current pose');
  check(rec.hb.some((h) => h.t > 21.5 && h.status === 5), 'its own heartbeat says CRITICAL while the autopilot is lost');
  check(exit.code === 0, `SIGTERM: exit code ${exit.code}`);
  check(said(/stopping: HOLD/, 23.9, 40), 'STATUSTEXT on SIGTERM: stopping: HOLD');
  const last = rec.sp[rec.sp.length - 1];
  check(last !== undefined && isHold(last, 0.1), 'the last setpoint is a hold');
  const runs = fs.existsSync(logDir) ? fs.readdirSync(logDir) : [];
  const run = runs.length === 1 ? path.join(logDir, runs[0]) : null;
  const csv = run && fs.existsSync(path.join(run, 'captures.csv')) ? fs.readFileSync(path.join(run, 'captures.csv'), 'utf8').trim().split('\n') : [];
  check(csv[0] === 'sequence,time_s,x_m,y_m,z_m,yaw_deg,landmark,sweep,ack,trigger_time_s' && csv.length - 1 === rec.cam.length,
    `captures.csv beside the log: ${csv.length - 1} rows for ${rec.cam.length} requests`);
  check(csv.slice(1).every((row) => { const f = row.split(','); return f[8] === '0' && f[9] !== ''; }),
    'every capture row carries the camera ack and trigger time');
  check(run !== null && fs.existsSync(path.join(run, 'flight.mcap')) && fs.statSync(path.join(run, 'flight.mcap')).size > 1000,
    'flight.mcap written');
  check(fwErr.join('').includes('wake-up latency p50'), 'health summary with the loop latency printed at exit');
  process.exit(failures === 0 ? 0 : 1);
}

main().catch((e) => { console.error(e); process.exit(1); });
