// SPDX-License-Identifier: Apache-2.0
// Interop between MPAR's MCAP code (components/bag) and the reference TypeScript MCAP stack.
//   MPAR_BAG_INTEROP_TOOL=<build>/bin/mpar_bag_interop_tool node --test tests/mcap_interop/
// (a) bags written by our writer are read by @mcap/core (stream + indexed readers, CRCs checked),
//     every message decoded with its embedded schema (@foxglove/rosmsg + rosmsg2-serialization)
//     and checked field by field; the summary must agree with the content.
// (b) bags written in rosbag2's layout by @mcap/core's McapWriter are read and checked by our
//     reader (mpar_bag_interop_tool check-foreign).
"use strict";

const { test } = require("node:test");
const assert = require("node:assert/strict");
const fs = require("node:fs");
const path = require("node:path");
const { execFileSync } = require("node:child_process");
const { McapIndexedReader, McapStreamReader, McapWriter } = require("@mcap/core");
const { loadDecompressHandlers } = require("@mcap/support");
const { parse } = require("@foxglove/rosmsg");
const { MessageReader, MessageWriter } = require("@foxglove/rosmsg2-serialization");
const sample = require("./sample.js");

const { TOOL, WORK } = require("./test_env.js").interopEnv("mpar_mcap_interop_");

// CRC-32 (zlib polynomial), written here so the check does not trust either implementation.
const CRC_TABLE = (() => {
  const t = new Uint32Array(256);
  for (let i = 0; i < 256; i++) {
    let c = i;
    for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
    t[i] = c >>> 0;
  }
  return t;
})();
function crc32(bytes) {
  let c = 0xffffffff;
  for (let i = 0; i < bytes.length; i++) c = CRC_TABLE[(c ^ bytes[i]) & 0xff] ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
}

function fileReadable(buf) {
  return {
    size: async () => BigInt(buf.length),
    read: async (offset, size) => buf.subarray(Number(offset), Number(offset + size)),
  };
}

async function readOurBag(file) {
  const buf = fs.readFileSync(file);
  const decompressHandlers = await loadDecompressHandlers();

  // Stream reader: every record in file order, chunk CRCs validated.
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(buf);
  const records = [];
  for (let r; (r = stream.nextRecord()); ) records.push(r);
  assert.ok(stream.done(), "stream reader reached the footer");
  const header = records.find((r) => r.type === "Header");
  assert.equal(header.profile, "ros2");

  // Indexed reader through footer -> summary.
  const reader = await McapIndexedReader.Initialize({ readable: fileReadable(buf), decompressHandlers });
  // Data-section and summary CRCs recomputed here.
  const dataEnd = Number(reader.dataEndOffset);
  assert.equal(reader.dataSectionCrc, crc32(buf.subarray(0, dataEnd)), "DataEnd data_section_crc");
  const footerAt = buf.length - 8 - 29;
  const summaryStart = Number(reader.footer.summaryStart);
  assert.equal(reader.footer.summaryCrc, crc32(buf.subarray(summaryStart, footerAt + 1 + 8 + 16)), "footer summary_crc");

  const decoders = new Map();
  for (const [id, schema] of reader.schemasById) {
    assert.equal(schema.encoding, "ros2msg");
    const text = new TextDecoder().decode(schema.data);
    decoders.set(id, new MessageReader(parse(text, { ros2: true })));
  }
  for (const ch of reader.channelsById.values()) {
    assert.equal(ch.messageEncoding, "cdr");
    assert.equal(reader.schemasById.get(ch.schemaId).name, sample.TOPIC_TYPES[ch.topic]);
    const qos = ch.metadata.get("offered_qos_profiles");
    assert.match(qos, /^- history: \d+\n  depth: \d+\n  reliability: \d+\n  durability: \d+\n  deadline:\n    sec: \d+\n    nsec: \d+\n/);
  }

  const counts = new Map();
  const frames = new Map();
  let minT = null;
  let maxT = null;
  let total = 0;
  let lastLog = -1n;
  for await (const msg of reader.readMessages({ validateCrcs: true })) {
    const ch = reader.channelsById.get(msg.channelId);
    const decoded = decoders.get(ch.schemaId).readMessage(msg.data);
    const { frame, diff } = sample.check(ch.topic, decoded);
    assert.equal(diff, "", `${ch.topic} frame ${frame}`);
    assert.equal(msg.logTime, sample.stampNs(frame) + sample.LOG_OFFSET_NS[ch.topic]);
    assert.ok(msg.logTime >= lastLog, "indexed reader yields log-time order");
    lastLog = msg.logTime;
    counts.set(msg.channelId, (counts.get(msg.channelId) ?? 0n) + 1n);
    if (!frames.has(ch.topic)) frames.set(ch.topic, new Set());
    frames.get(ch.topic).add(frame);
    minT = minT === null || msg.logTime < minT ? msg.logTime : minT;
    maxT = maxT === null || msg.logTime > maxT ? msg.logTime : maxT;
    total++;
  }
  // The stream reader saw exactly the same messages.
  assert.equal(records.filter((r) => r.type === "Message").length, total);
  for (const topic of Object.keys(sample.TOPIC_TYPES)) assert.equal(frames.get(topic).size, sample.FRAMES, topic);

  const st = reader.statistics;
  assert.equal(st.messageCount, BigInt(total));
  assert.equal(st.messageStartTime, minT);
  assert.equal(st.messageEndTime, maxT);
  assert.equal(st.channelCount, reader.channelsById.size);
  assert.equal(st.schemaCount, reader.schemasById.size);
  assert.equal(st.chunkCount, reader.chunkIndexes.length);
  assert.equal(records.filter((r) => r.type === "Chunk").length, 0); // includeChunks off
  for (const [id, n] of counts) assert.equal(st.channelMessageCounts.get(id), n);

  // A time/topic query through the indexes matches the formulas.
  const start = sample.stampNs(10);
  const end = sample.stampNs(20);
  let n = 0;
  for await (const msg of reader.readMessages({ topics: [sample.TF_TOPIC], startTime: start, endTime: end })) {
    assert.equal(reader.channelsById.get(msg.channelId).topic, sample.TF_TOPIC);
    n++;
  }
  assert.equal(n, 10); // mcap-ts endTime is inclusive: tf frames 10..19 (frame 20's tf is 1 us later)
  return total;
}

for (const compression of ["none", "zstd", "lz4"]) {
  test(`reference reader decodes our ${compression} bag`, async () => {
    const file = path.join(WORK, `ours_${compression}.mcap`);
    execFileSync(TOOL, ["write-sample", file, compression]);
    const total = await readOurBag(file);
    assert.equal(total, 3 * sample.FRAMES);
  });
}

class FileWritable {
  constructor() {
    this.chunks = [];
    this.pos = 0n;
  }
  position() {
    return this.pos;
  }
  async write(data) {
    this.chunks.push(Buffer.from(data));
    this.pos += BigInt(data.length);
  }
  get() {
    return Buffer.concat(this.chunks);
  }
}

async function writeForeignBag(file, compressChunk) {
  const writable = new FileWritable();
  const writer = new McapWriter({ writable, useChunks: true, chunkSize: 2048, compressChunk });
  await writer.start({ profile: "ros2", library: "mcap-ts (rosbag2 layout, MPAR interop test)" });
  const channels = {};
  for (const [topic, type] of Object.entries(sample.TOPIC_TYPES)) {
    const text = sample.DEFINITIONS[type];
    const schemaId = await writer.registerSchema({ name: type, encoding: "ros2msg", data: new TextEncoder().encode(text) });
    // Jazzy's named QoS form, to show our reader copes with either.
    const qos = "- history: keep_last\n  depth: 10\n  reliability: reliable\n  durability: volatile\n" +
      "  deadline:\n    sec: 9223372036\n    nsec: 854775807\n  lifespan:\n    sec: 9223372036\n    nsec: 854775807\n" +
      "  liveliness: automatic\n  liveliness_lease_duration:\n    sec: 9223372036\n    nsec: 854775807\n" +
      "  avoid_ros_namespace_conventions: false";
    const channelId = await writer.registerChannel({
      topic, schemaId, messageEncoding: "cdr", metadata: new Map([["offered_qos_profiles", qos]]),
    });
    channels[topic] = { channelId, writer: new MessageWriter(parse(text, { ros2: true })) };
  }
  for (let f = 0; f < sample.FRAMES; f++) {
    for (const topic of Object.keys(sample.TOPIC_TYPES)) {
      const t = sample.stampNs(f) + sample.LOG_OFFSET_NS[topic];
      const c = channels[topic];
      await writer.addMessage({ channelId: c.channelId, sequence: f, logTime: t, publishTime: t, data: c.writer.writeMessage(sample.message(topic, f)) });
    }
  }
  await writer.addMetadata({ name: "rosbag2", metadata: new Map([["serialized_metadata", "rosbag2_bagfile_information: {}"]]) });
  await writer.end();
  fs.writeFileSync(file, writable.get());
}

test("our reader decodes a bag written by McapWriter (uncompressed)", async () => {
  const file = path.join(WORK, "foreign_none.mcap");
  await writeForeignBag(file, undefined);
  const out = execFileSync(TOOL, ["check-foreign", file, String(sample.FRAMES)]).toString();
  assert.match(out, /\(indexed\): 90 messages, 0 failures/);
  assert.match(out, /\(linear\): 90 messages, 0 failures/);
});

test("our reader decodes a bag written by McapWriter (zstd chunks)", async () => {
  const zstd = require("@foxglove/wasm-zstd");
  await zstd.isLoaded;
  const file = path.join(WORK, "foreign_zstd.mcap");
  await writeForeignBag(file, (data) => ({ compression: "zstd", compressedData: zstd.compress(data, 3) }));
  const out = execFileSync(TOOL, ["check-foreign", file, String(sample.FRAMES)]).toString();
  assert.match(out, /\(indexed\): 90 messages, 0 failures/);
  assert.match(out, /\(linear\): 90 messages, 0 failures/);
});
