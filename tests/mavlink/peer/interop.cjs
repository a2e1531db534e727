// node-mavlink as the independent peer of saflip's MAVLink codec (test_mavlink_interop):
//   node interop.cjs encode SPEC.json [KEYHEX]  -> one hex frame per line, for saflip to parse
//   node interop.cjs decode FRAMES.hex [KEYHEX] -> one JSON object per frame saflip made
// SPEC.json: [{"msgname", "sysid", "compid", "seq", "sign": bool, "timestamp_ms": signing time
// (ms since 1970), "fields": {snake_case}}...].
// decode prints {"msgid", "name", "sysid", "compid", "seq", "len", "signed", "signature_ok",
// "fields"} per frame node-mavlink accepted (its splitter checks the CRC), then
// {"summary": {"valid", "invalid", "unknown"}}. Exit 1 with the error on stderr on failure.
"use strict";
const fs = require("fs");
const m = require("./mavlink_json.cjs");

function encode(specPath, key) {
  const spec = JSON.parse(fs.readFileSync(specPath, "utf8"));
  for (const c of spec) {
    const clazz = m.classByName(c.msgname);
    if (!clazz) throw new Error(`unknown message ${c.msgname}`);
    const msg = m.fromJson(clazz, c.fields);
    const buf = m.serialize(msg, { sysid: c.sysid, compid: c.compid, seq: c.seq, key: c.sign ? key : null, timestampMs: c.timestamp_ms });
    process.stdout.write(buf.toString("hex") + "\n");
  }
}

function decode(framesPath, key) {
  const lines = fs.readFileSync(framesPath, "utf8").split("\n").filter((l) => l.length > 0);
  const reader = m.packetReader(key, (p) => {
    const out = {
      msgid: p.header.msgid,
      name: p.clazz ? p.clazz.MSG_NAME : null,
      sysid: p.header.sysid,
      compid: p.header.compid,
      seq: p.header.seq,
      len: p.header.payloadLength,
      signed: p.signed,
      signature_ok: p.signatureOk,
      fields: p.clazz ? m.toJson(p.clazz, p.data) : null,
    };
    process.stdout.write(JSON.stringify(out) + "\n");
  });
  for (const l of lines) reader.write(Buffer.from(l, "hex"));
  reader.splitter.on("end", () => {});
  setImmediate(() => {
    const s = reader.splitter;
    process.stdout.write(
      JSON.stringify({ summary: { valid: s.validPackages, invalid: s.invalidPackages, unknown: s.unknownPackagesCount } }) +
        "\n",
    );
  });
}

try {
  const [mode, path, keyHex] = process.argv.slice(2);
  const key = m.keyFromHex(keyHex);
  if (mode === "encode") encode(path, key);
  else if (mode === "decode") decode(path, key);
  else throw new Error("usage: interop.cjs encode SPEC.json [KEYHEX] | decode FRAMES.hex [KEYHEX]");
} catch (e) {
  process.stderr.write(`interop.cjs: ${e.message}\n`);
  process.exit(1);
}
