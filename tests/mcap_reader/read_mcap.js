// Reads an MCAP file with @mcap/core twice: once front to back (McapStreamReader, every record,
// chunk and data-section CRCs checked) and once through its summary and chunk indexes
// (McapIndexedReader, as Foxglove and other indexed readers open a file). Prints one JSON object:
// {"header", "schemas", "channels", "statistics", "stream": [messages], "indexed": [messages]},
// a message being {"channel", "topic", "sequence", "log_time", "publish_time", "size", "sum"}
// (times as decimal strings: they are 64-bit; sum: the data bytes added up). Exit 1 with the
// reader's error on stderr when either read fails.
//   node read_mcap.js FILE.mcap
"use strict";
const fs = require("fs");
const { McapStreamReader, McapIndexedReader } = require("@mcap/core");

function sum(bytes) {
  let s = 0;
  for (const b of bytes) s += b;
  return s;
}

function message(m, channels) {
  return {
    channel: m.channelId,
    topic: channels.get(m.channelId).topic,
    sequence: m.sequence,
    log_time: m.logTime.toString(),
    publish_time: m.publishTime.toString(),
    size: m.data.length,
    sum: sum(m.data),
  };
}

async function main() {
  const path = process.argv[2];
  const bytes = fs.readFileSync(path);
  const out = { stream: [], indexed: [] };

  const stream = new McapStreamReader({ validateCrcs: true });
  stream.append(bytes);
  const channels = new Map();
  let record;
  let footer = false;
  while ((record = stream.nextRecord()) !== undefined) {
    if (record.type === "Channel") channels.set(record.id, record);
    if (record.type === "Message") out.stream.push(message(record, channels));
    if (record.type === "Footer") footer = true;
  }
  if (!footer || !stream.done()) throw new Error("the stream reader found no complete file");

  const file = {
    size: async () => BigInt(bytes.length),
    read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
  };
  const indexed = await McapIndexedReader.Initialize({ readable: file });
  out.header = { profile: indexed.header.profile, library: indexed.header.library };
  out.schemas = [...indexed.schemasById.values()].map((s) => ({
    id: s.id, name: s.name, encoding: s.encoding, text: new TextDecoder().decode(s.data),
  }));
  out.channels = [...indexed.channelsById.values()].map((c) => ({
    id: c.id, schema: c.schemaId, topic: c.topic, encoding: c.messageEncoding,
    metadata: Object.fromEntries(c.metadata),
  }));
  const st = indexed.statistics;
  out.statistics = {
    messages: st.messageCount.toString(), schemas: st.schemaCount, channels: st.channelCount,
    chunks: st.chunkCount, metadata: st.metadataCount,
  };
  for await (const m of indexed.readMessages()) out.indexed.push(message(m, indexed.channelsById));
  process.stdout.write(JSON.stringify(out) + "\n");
}

main().catch((e) => {
  process.stderr.write("read_mcap.js: " + (e && e.stack ? e.stack : e) + "\n");
  process.exit(1);
});
