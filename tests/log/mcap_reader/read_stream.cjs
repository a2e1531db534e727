// Reads an MCAP file with @mcap/core's McapStreamReader only (records in file order, CRCs
// validated), which needs no summary or footer: what is left of a log whose writer was killed.
// Prints {"messages": [seq...], "done": bool} as JSON, where each message's JSON payload carries
// "seq"; "done" is true only when the file ends with footer and magic. Exit code 1 with the
// reader's error on stderr when a record it read is malformed (a bad CRC, a bad length).
"use strict";
const fs = require("fs");
const { McapStreamReader } = require("@mcap/core");

const buf = fs.readFileSync(process.argv[2]);
const stream = new McapStreamReader({ validateCrcs: true });
stream.append(new Uint8Array(buf.buffer, buf.byteOffset, buf.byteLength));
const messages = [];
try {
  for (let rec; (rec = stream.nextRecord()) !== undefined; ) {
    if (rec.type === "Message") messages.push(JSON.parse(new TextDecoder().decode(rec.data)).seq);
  }
} catch (e) {
  process.stderr.write(String(e && e.stack ? e.stack : e) + "\n");
  process.exit(1);
}
process.stdout.write(JSON.stringify({ messages, done: stream.done() }));
