// node-mavlink messages to and from plain JSON with the XML's snake_case field names, in the
// format of ../shared/data/mavlink/golden.json: 64-bit integers as strings, a float NaN as "NaN",
// "N x V" for a run of N equal array values, char arrays as strings. Shared by interop.cjs and
// fake_autopilot.cjs.
"use strict";
const mavlink = require("node-mavlink");

const REGISTRY = { ...mavlink.minimal.REGISTRY, ...mavlink.common.REGISTRY };

function classOf(msgid) {
  return REGISTRY[msgid] || null;
}

function classByName(name) {
  for (const clazz of Object.values(REGISTRY)) {
    if (clazz.MSG_NAME === name) return clazz;
  }
  return null;
}

function expand(values) {
  const out = [];
  for (const v of values) {
    const m = typeof v === "string" ? /^(\d+) x (.+)$/.exec(v) : null;
    if (m) {
      for (let i = 0; i < Number(m[1]); i++) out.push(Number(m[2]));
    } else {
      out.push(v);
    }
  }
  return out;
}

function scalarFromJson(type, v) {
  if (type.startsWith("uint64_t") || type.startsWith("int64_t")) return BigInt(v);
  if (type.startsWith("float") || type.startsWith("double")) return v === "NaN" ? NaN : Number(v);
  return Number(v);
}

function scalarToJson(type, v) {
  if (typeof v === "bigint") return v.toString();
  if (typeof v === "number" && Number.isNaN(v)) return "NaN";
  if (type.startsWith("float") && typeof v === "number") return Math.fround(v);
  return v;
}

/** Builds a message instance of `clazz` from snake_case fields (missing ones stay default). */
function fromJson(clazz, fields) {
  const m = new clazz();
  for (const f of clazz.FIELDS) {
    if (!(f.source in fields)) continue;
    const v = fields[f.source];
    if (f.type === "char[]") {
      m[f.name] = String(v);
    } else if (f.type.endsWith("[]")) {
      m[f.name] = expand(v).map((x) => scalarFromJson(f.type, x));
    } else {
      m[f.name] = scalarFromJson(f.type, v);
    }
  }
  return m;
}

/** Every field of a decoded message, snake_case. */
function toJson(clazz, m) {
  const out = {};
  for (const f of clazz.FIELDS) {
    const v = m[f.name];
    if (f.type === "char[]") {
      out[f.source] = String(v).replace(/\0+$/, "");
    } else if (f.type.endsWith("[]")) {
      out[f.source] = Array.from(v).map((x) => scalarToJson(f.type, x));
    } else {
      out[f.source] = scalarToJson(f.type, v);
    }
  }
  return out;
}

function keyFromHex(hex) {
  if (!hex) return null;
  if (!/^[0-9a-fA-F]{64}$/.test(hex)) throw new Error("key: expected 64 hex digits");
  return Buffer.from(hex, "hex");
}

/** Serialises one message; signed when `key` is given (10 us timestamp from `timestampMs`). */
function serialize(msg, { sysid, compid, seq, key = null, linkId = 0, timestampMs = Date.now() }) {
  const flags = key ? mavlink.MavLinkProtocolV2.IFLAG_SIGNED : 0;
  const protocol = new mavlink.MavLinkProtocolV2(sysid, compid, flags);
  const unsigned = protocol.serialize(msg, seq & 255);
  return key ? protocol.sign(unsigned, linkId, key, timestampMs) : unsigned;
}

/**
 * Splits a byte stream into packets (CRC checked by node-mavlink's splitter) and calls
 * onPacket({header, clazz, data, signed, signatureOk}) for each. Returns a function taking
 * Buffers, and the splitter (for its counters).
 */
function packetReader(key, onPacket) {
  const splitter = new mavlink.MavLinkPacketSplitter();
  const parser = new mavlink.MavLinkPacketParser();
  splitter.pipe(parser);
  parser.on("data", (packet) => {
    const clazz = classOf(packet.header.msgid);
    const data = clazz ? packet.protocol.data(packet.payload, clazz) : null;
    const signed = packet.signature !== null;
    onPacket({
      packet,
      header: packet.header,
      clazz,
      data,
      signed,
      signatureOk: signed && key ? packet.signature.matches(key) : null,
    });
  });
  return { write: (buf) => splitter.write(buf), splitter, end: () => splitter.end() };
}

module.exports = { mavlink, REGISTRY, classOf, classByName, fromJson, toJson, keyFromHex, serialize, packetReader };
