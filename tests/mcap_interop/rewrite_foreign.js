// SPDX-License-Identifier: Apache-2.0
// Rewrites a recorded bag with the reference TypeScript MCAP stack only, in rosbag2's layout, so
// that our player can be tested on a bag our writer never touched (test_foreign_bag):
//   node rewrite_foreign.js <in.mcap> <out.mcap>
// Every message is decoded with the schema embedded in <in.mcap> (@foxglove/rosmsg +
// @foxglove/rosmsg2-serialization MessageReader) and encoded again with MessageWriter; the file
// is written by @mcap/core's McapWriter the way rosbag2_storage_mcap does: profile `ros2`,
// `ros2msg` schemas, `cdr` channels with `offered_qos_profiles`, zstd chunks of 768 KiB,
// per-channel sequence numbers, a `rosbag2` Metadata record.
"use strict";

const fs = require("node:fs");
const { McapIndexedReader, McapWriter } = require("@mcap/core");
const { loadDecompressHandlers } = require("@mcap/support");
const { parse } = require("@foxglove/rosmsg");
const { MessageReader, MessageWriter } = require("@foxglove/rosmsg2-serialization");
const zstd = require("@foxglove/wasm-zstd");

class FileWritable {
  constructor(fd) {
    this.fd = fd;
    this.pos = 0n;
  }
  position() {
    return this.pos;
  }
  async write(data) {
    fs.writeSync(this.fd, data);
    this.pos += BigInt(data.length);
  }
}

async function main() {
  const [input, output] = process.argv.slice(2);
  if (!input || !output) {
    console.error("usage: node rewrite_foreign.js <in.mcap> <out.mcap>");
    process.exit(2);
  }
  await zstd.isLoaded;
  const buf = fs.readFileSync(input);
  const reader = await McapIndexedReader.Initialize({
    readable: { size: async () => BigInt(buf.length), read: async (o, s) => buf.subarray(Number(o), Number(o + s)) },
    decompressHandlers: await loadDecompressHandlers(),
  });
  if (reader.header.profile !== "ros2") throw new Error(`${input}: profile '${reader.header.profile}', expected ros2`);

  const fd = fs.openSync(output, "w");
  const writer = new McapWriter({
    writable: new FileWritable(fd),
    useChunks: true,
    chunkSize: 786432,
    compressChunk: (data) => ({ compression: "zstd", compressedData: zstd.compress(data, 1) }),
  });
  await writer.start({ profile: "ros2", library: "mcap-ts McapWriter (rosbag2 layout, MPAR foreign-bag test)" });

  const schemas = new Map();  // input schema id -> { id, reader, writer }
  for (const [id, s] of reader.schemasById) {
    if (s.encoding !== "ros2msg") throw new Error(`${input}: schema ${s.name} has encoding ${s.encoding}`);
    const definition = parse(new TextDecoder().decode(s.data), { ros2: true });
    schemas.set(id, {
      id: await writer.registerSchema({ name: s.name, encoding: "ros2msg", data: s.data }),
      reader: new MessageReader(definition),
      writer: new MessageWriter(definition),
    });
  }
  const channels = new Map();  // input channel id -> { id, schema, sequence }
  for (const [id, c] of reader.channelsById) {
    const schema = schemas.get(c.schemaId);
    const qos = c.metadata.get("offered_qos_profiles");
    if (qos === undefined) throw new Error(`${input}: channel ${c.topic} has no offered_qos_profiles`);
    channels.set(id, {
      id: await writer.registerChannel({
        topic: c.topic, schemaId: schema.id, messageEncoding: "cdr", metadata: new Map([["offered_qos_profiles", qos]]),
      }),
      schema,
      sequence: 0,
    });
  }

  let messages = 0, identical = 0;
  for await (const m of reader.readMessages()) {
    const c = channels.get(m.channelId);
    const data = c.schema.writer.writeMessage(c.schema.reader.readMessage(m.data));
    if (Buffer.compare(Buffer.from(data), Buffer.from(m.data)) === 0) identical++;
    await writer.addMessage({ channelId: c.id, sequence: c.sequence++, logTime: m.logTime, publishTime: m.publishTime, data });
    messages++;
  }
  await writer.addMetadata({
    name: "rosbag2",
    metadata: new Map([["serialized_metadata", `rosbag2_bagfile_information:\n  version: 8\n  storage_identifier: mcap\n  message_count: ${messages}\n`]]),
  });
  await writer.end();
  fs.closeSync(fd);
  console.log(`rewrote ${messages} messages on ${channels.size} topics from ${input} into ${output} ` +
              `(${identical} re-encoded byte for byte as recorded)`);
}

main().catch((e) => {
  console.error(`rewrite_foreign: ${e.message}`);
  process.exit(1);
});
