// Reads an MCAP file with the official @mcap/core reader and prints what it found as JSON, for
// the C++ read-back test to check. Both readers run: the stream reader (every record in file
// order, CRCs validated) and the indexed reader (footer, summary, chunk and message indexes).
// Exit code 1 with the reader's error on stderr when either rejects the file.
"use strict";
const fs = require("fs");
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");

async function main() {
  const path = process.argv[2];
  const buf = fs.readFileSync(path);
  const bytes = new Uint8Array(buf.buffer, buf.byteOffset, buf.byteLength);

  const stream = new McapStreamReader({ validateCrcs: true });
  stream.append(bytes);
  const recordTypes = {};
  let streamMessages = 0;
  for (let rec; (rec = stream.nextRecord()) !== undefined; ) {
    recordTypes[rec.type] = (recordTypes[rec.type] || 0) + 1;
    if (rec.type === "Message") streamMessages += 1;
  }
  if (!stream.done()) throw new Error("stream reader: file ended before the footer and magic");

  const readable = {
    size: async () => BigInt(bytes.byteLength),
    read: async (offset, length) => bytes.subarray(Number(offset), Number(offset) + Number(length)),
  };
  const reader = await McapIndexedReader.Initialize({ readable });
  const channels = [];
  for (const ch of reader.channelsById.values()) {
    const schema = reader.schemasById.get(ch.schemaId);
    channels.push({
      id: ch.id,
      topic: ch.topic,
      messageEncoding: ch.messageEncoding,
      schemaName: schema ? schema.name : null,
      schemaEncoding: schema ? schema.encoding : null,
      schemaTitle: schema ? JSON.parse(new TextDecoder().decode(schema.data)).title : null,
    });
  }
  const counts = {};
  const first = {};
  const topicOf = new Map(channels.map((c) => [c.id, c.topic]));
  let lastTime = -1n;
  let ordered = true;
  for await (const msg of reader.readMessages()) {
    const topic = topicOf.get(msg.channelId);
    counts[topic] = (counts[topic] || 0) + 1;
    if (msg.logTime < lastTime) ordered = false;
    lastTime = msg.logTime;
    const decoded = JSON.parse(new TextDecoder().decode(msg.data));
    if (!(topic in first)) first[topic] = decoded;
  }
  const stats = reader.statistics;
  const out = {
    recordTypes,
    streamMessages,
    channels,
    counts,
    first,
    ordered,
    chunkCount: reader.chunkIndexes.length,
    statistics: stats
      ? { messageCount: Number(stats.messageCount), channelCount: stats.channelCount, chunkCount: stats.chunkCount }
      : null,
  };
  process.stdout.write(JSON.stringify(out));
}

main().catch((e) => {
  process.stderr.write(String(e && e.stack ? e.stack : e) + "\n");
  process.exit(1);
});
