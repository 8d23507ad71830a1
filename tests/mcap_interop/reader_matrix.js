// SPDX-License-Identifier: Apache-2.0
// Writes the foreign-writer corpus for MPAR's MCAP reader test (components/bag/test/
// foreign_matrix_test.cpp, ctest fixture mcap_reader_matrix):
//   node reader_matrix.js <out dir>
// Every file holds the same content (schemas, a schemaless channel, 90 messages whose log times
// are out of file order within and across chunks and outside chunks, with ties; attachments;
// metadata), laid out in every way the MCAP specification allows:
//  - "w_*": @mcap/core McapWriter over its options (useChunks, useStatistics, useSummaryOffsets,
//    useChunkIndex, useMessageIndex, repeatSchemas, repeatChannels, useAttachmentIndex,
//    useMetadataIndex; chunk options only with chunks), uncompressed or zstd chunks.
//  - "b_*": hand-placed records (@mcap/core McapRecordBuilder) for what McapWriter cannot do:
//    padded records (extra bytes that readers must skip), messages outside chunks next to
//    chunks, a summary with Statistics but no Schema/Channel records, Statistics without
//    per-channel counts, no summary at all.
//  - empty files, and damaged files that must give an error, never fewer messages.
// manifest.json says, per file, what a reader must find (messages in log-time order, file order
// for equal times, with payload CRC-32) and whether a summary-based open is expected.
"use strict";

const fs = require("node:fs");
const path = require("node:path");
const { McapWriter, McapRecordBuilder } = require("@mcap/core");
const zstd = require("@foxglove/wasm-zstd");

// CRC-32 (zlib polynomial), written here so that neither implementation under test is trusted.
const CRC_TABLE = (() => {
  const t = new Uint32Array(256);
  for (let i = 0; i < 256; i++) {
    let c = i;
    for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
    t[i] = c >>> 0;
  }
  return t;
})();
function crc32(bytes, c = 0xffffffff, final = true) {
  for (let i = 0; i < bytes.length; i++) c = CRC_TABLE[(c ^ bytes[i]) & 0xff] ^ (c >>> 8);
  return final ? (c ^ 0xffffffff) >>> 0 : c;
}

// Fixed-seed LCG (Numerical Recipes constants): same corpus on every run.
function lcg(seed) {
  let s = seed >>> 0;
  // The low bits of an LCG have short periods: hand out the high 24 bits only.
  return () => (s = (Math.imul(s, 1664525) + 1013904223) >>> 0) >>> 8;
}

const enc = new TextEncoder();
const BASE = 1_000_000_000n;

function makeContent() {
  const schemas = [
    { name: "mpar_test/msg/Alpha", encoding: "ros2msg", data: enc.encode("uint8[] data\n") },
    { name: "mpar_test/msg/Beta", encoding: "ros2msg", data: enc.encode("float64 x\nstring note\n") },
  ];
  // schema: index into schemas, or -1 for a schemaless channel (schema id 0).
  const channels = [
    { topic: "/alpha", schema: 0, messageEncoding: "cdr", metadata: new Map([["offered_qos_profiles", ""]]) },
    { topic: "/beta", schema: 1, messageEncoding: "cdr", metadata: new Map() },
    { topic: "/alpha2", schema: 0, messageEncoding: "cdr", metadata: new Map([["k", "v"]]) },
    { topic: "/schemaless", schema: -1, messageEncoding: "json", metadata: new Map() },
    { topic: "/never", schema: 1, messageEncoding: "cdr", metadata: new Map() },  // no messages
  ];
  const r = lcg(20261218);
  const messages = [];
  for (let i = 0; i < 90; i++) {
    const ch = r() % 4;
    // 1 us grid, jittered by -3.5..+3.5 us in 0.5 us steps: out of order, many equal times.
    let t = BASE + BigInt(i) * 1000n + BigInt(((r() % 15) - 7) * 500);
    if (i === 45) t = BASE - 1n;                 // a late message: earliest of all, mid-file
    if (i === 70) t = messages[10].logTime;       // a tie 60 messages apart
    const size = i % 17 === 0 ? 0 : r() % 200;
    const data = new Uint8Array(size);
    for (let k = 0; k < size; k++) data[k] = r() & 0xff;
    messages.push({ ch, sequence: i, logTime: t, publishTime: t + 100n + BigInt(i), data });
  }
  const attachments = [
    { at: 0, name: "calibration.yaml", mediaType: "application/yaml", logTime: BASE + 5n, createTime: 42n,
      data: enc.encode("camera_matrix: [1, 0, 0]\n".repeat(12)) },
    { at: 50, name: "empty.bin", mediaType: "application/octet-stream", logTime: BASE + 50000n, createTime: 0n,
      data: new Uint8Array(0) },
  ];
  const metadata = [
    { at: 20, name: "rosbag2", metadata: new Map([["serialized_metadata", "rosbag2_bagfile_information:\n  version: 8\n"]]) },
    { at: 90, name: "site", metadata: new Map([["a", "1"], ["empty", ""]]) },
  ];
  return { schemas, channels, messages, attachments, metadata };
}

function expectedOf(content, { topics }) {
  const order = content.messages.map((m, i) => ({ m, i }));
  order.sort((a, b) => (a.m.logTime < b.m.logTime ? -1 : a.m.logTime > b.m.logTime ? 1 : a.i - b.i));
  const counts = {};
  for (const t of topics) counts[t] = 0;
  for (const m of content.messages) counts[content.channels[m.ch].topic]++;
  return {
    message_count: content.messages.length,
    topics: topics.map((t) => {
      const c = content.channels.find((x) => x.topic === t);
      return { topic: t, count: counts[t], type: c.schema < 0 ? "" : content.schemas[c.schema].name,
               encoding: c.messageEncoding };
    }),
    messages: order.map(({ m }) => ({
      topic: content.channels[m.ch].topic, sequence: m.sequence, log_time: String(m.logTime),
      publish_time: String(m.publishTime), size: m.data.length, crc: crc32(m.data),
    })),
    attachments: content.attachments.map((a) => ({
      name: a.name, media_type: a.mediaType, log_time: String(a.logTime), create_time: String(a.createTime),
      size: a.data.length, crc: crc32(a.data),
    })),
    metadata: content.metadata.map((m) => ({ name: m.name, metadata: Object.fromEntries(m.metadata) })),
  };
}

class Sink {
  constructor() { this.parts = []; this.pos = 0n; }
  position() { return this.pos; }
  async write(data) { this.parts.push(Buffer.from(data)); this.pos += BigInt(data.length); }
  bytes() { return Buffer.concat(this.parts); }
}

// Content through McapWriter: attachments and metadata interleaved with the messages.
async function writeWithMcapWriter(content, opts) {
  const sink = new Sink();
  const w = new McapWriter({
    writable: sink, chunkSize: 700, ...opts.writer,
    compressChunk: opts.zstd ? (d) => ({ compression: "zstd", compressedData: zstd.compress(d, 3) }) : undefined,
  });
  await w.start({ profile: "ros2", library: "@mcap/core McapWriter (MPAR reader matrix)" });
  const schemaIds = [];
  for (const s of content.schemas) schemaIds.push(await w.registerSchema(s));
  const channelIds = [];
  for (const c of content.channels) {
    channelIds.push(await w.registerChannel({ topic: c.topic, schemaId: c.schema < 0 ? 0 : schemaIds[c.schema],
                                              messageEncoding: c.messageEncoding, metadata: c.metadata }));
  }
  for (let i = 0; i <= content.messages.length; i++) {
    for (const a of content.attachments) if (a.at === i) await w.addAttachment(a);
    for (const m of content.metadata) if (m.at === i) await w.addMetadata(m);
    if (i === content.messages.length) break;
    const m = content.messages[i];
    await w.addMessage({ channelId: channelIds[m.ch], sequence: m.sequence, logTime: m.logTime,
                         publishTime: m.publishTime, data: m.data });
  }
  await w.end();
  return sink.bytes();
}

// Content through hand-placed records. layout: "chunked" (8 messages a chunk), "loose" (no
// chunks) or "mixed" (groups of 8 alternate between a chunk and loose records).
function writeWithRecordBuilder(content, o) {
  const b = new McapRecordBuilder({ padRecords: o.pad });
  b.writeMagic();
  b.writeHeader({ profile: "ros2", library: "@mcap/core McapRecordBuilder (MPAR reader matrix)" });
  const schemaRecs = content.schemas.map((s, i) => ({ id: i + 1, ...s }));
  const channelRecs = content.channels.map((c, i) => ({
    id: i + 3, schemaId: c.schema < 0 ? 0 : c.schema + 1, topic: c.topic, messageEncoding: c.messageEncoding,
    metadata: c.metadata,
  }));
  const written = new Set();  // schema/channel records already in the data section
  const chunkIndexes = [], attachmentIndexes = [], metadataIndexes = [];
  const stats = { messageCount: 0n, schemaCount: schemaRecs.length, channelCount: channelRecs.length,
                  attachmentCount: 0, metadataCount: 0, chunkCount: 0, messageStartTime: 0n, messageEndTime: 0n,
                  channelMessageCounts: new Map() };
  const define = (rb, m) => {
    const ch = channelRecs[m.ch];
    if (ch.schemaId !== 0 && !written.has(`s${ch.schemaId}`)) { rb.writeSchema(schemaRecs[ch.schemaId - 1]); written.add(`s${ch.schemaId}`); }
    if (!written.has(`c${ch.id}`)) { rb.writeChannel(ch); written.add(`c${ch.id}`); }
  };
  const count = (m) => {
    if (stats.messageCount === 0n || m.logTime < stats.messageStartTime) stats.messageStartTime = m.logTime;
    if (stats.messageCount === 0n || m.logTime > stats.messageEndTime) stats.messageEndTime = m.logTime;
    stats.messageCount++;
    const id = channelRecs[m.ch].id;
    stats.channelMessageCounts.set(id, (stats.channelMessageCounts.get(id) ?? 0n) + 1n);
  };
  const asRecord = (m) => ({ channelId: channelRecs[m.ch].id, sequence: m.sequence, logTime: m.logTime,
                             publishTime: m.publishTime, data: m.data });
  const extras = (i) => {
    for (const a of content.attachments) {
      if (a.at !== i) continue;
      const offset = BigInt(b.length);
      const length = b.writeAttachment(a);
      attachmentIndexes.push({ offset, length, logTime: a.logTime, createTime: a.createTime,
                               dataSize: BigInt(a.data.length), name: a.name, mediaType: a.mediaType });
      stats.attachmentCount++;
    }
    for (const m of content.metadata) {
      if (m.at !== i) continue;
      const offset = BigInt(b.length);
      metadataIndexes.push({ offset, length: b.writeMetadata(m), name: m.name });
      stats.metadataCount++;
    }
  };
  const msgs = content.messages;
  for (let g = 0; g * 8 < msgs.length; g++) {
    const group = msgs.slice(g * 8, g * 8 + 8);
    const chunked = o.layout === "chunked" || (o.layout === "mixed" && g % 2 === 0);
    if (!chunked) {
      group.forEach((m, k) => { extras(g * 8 + k); define(b, m); b.writeMessage(asRecord(m)); count(m); });
      continue;
    }
    for (let k = 0; k < group.length; k++) extras(g * 8 + k);  // attachments/metadata go before the chunk
    const cb = new McapRecordBuilder({ padRecords: o.pad });
    const perChannel = new Map();
    let lo = group[0].logTime, hi = group[0].logTime;
    for (const m of group) {
      define(cb, m);
      const id = channelRecs[m.ch].id;
      if (!perChannel.has(id)) perChannel.set(id, []);
      perChannel.get(id).push([m.logTime, BigInt(cb.length)]);
      cb.writeMessage(asRecord(m));
      count(m);
      if (m.logTime < lo) lo = m.logTime;
      if (m.logTime > hi) hi = m.logTime;
    }
    const records = cb.buffer.slice();
    const compressed = g % 4 === 2 ? zstd.compress(records, 3) : records;
    const compression = g % 4 === 2 ? "zstd" : "";
    if (o.chunkTimeLie && g === 2) lo = hi;  // damaged: the header hides the chunk's early messages
    const chunkStart = BigInt(b.length);
    const chunkLength = b.writeChunk({ messageStartTime: lo, messageEndTime: hi, uncompressedSize: BigInt(records.length),
                                       uncompressedCrc: crc32(records), compression, records: compressed });
    stats.chunkCount++;
    const messageIndexOffsets = new Map();
    const miStart = BigInt(b.length);
    if (o.messageIndex) {
      for (const [id, recs] of perChannel) {
        messageIndexOffsets.set(id, BigInt(b.length));
        b.writeMessageIndex({ channelId: id, records: recs });
      }
    }
    chunkIndexes.push({ messageStartTime: lo, messageEndTime: hi, chunkStartOffset: chunkStart, chunkLength,
                        messageIndexOffsets, messageIndexLength: BigInt(b.length) - miStart, compression,
                        compressedSize: BigInt(compressed.length), uncompressedSize: BigInt(records.length) });
  }
  extras(msgs.length);
  const dataCrc = crc32(b.buffer);
  b.writeDataEnd({ dataSectionCrc: dataCrc });

  if (o.statsWrong === "understate") {  // damaged: one message on /beta not counted
    stats.messageCount--;
    const id = channelRecs[1].id;
    stats.channelMessageCounts.set(id, stats.channelMessageCounts.get(id) - 1n);
  }
  if (o.statsWrong === "chunk_count") stats.chunkCount--;
  if (o.dropChunkIndex) chunkIndexes.splice(3, 1);
  if (o.stats === "nocounts") stats.channelMessageCounts = new Map();

  const summaryStart = BigInt(b.length);
  const groups = [];
  const group = (opcode, fn) => {
    const start = BigInt(b.length);
    fn();
    if (BigInt(b.length) > start) groups.push({ groupOpcode: opcode, groupStart: start, groupLength: BigInt(b.length) - start });
  };
  if (o.summarySchemas) group(0x03, () => schemaRecs.forEach((s) => b.writeSchema(s)));
  if (o.summaryChannels) group(0x04, () => channelRecs.forEach((c) => b.writeChannel(c)));
  if (o.stats !== "none") group(0x0b, () => b.writeStatistics(stats));
  if (o.chunkIndex) group(0x08, () => chunkIndexes.forEach((c) => b.writeChunkIndex(c)));
  if (o.attachmentIndex) group(0x0a, () => attachmentIndexes.forEach((a) => b.writeAttachmentIndex(a)));
  if (o.metadataIndex) group(0x0d, () => metadataIndexes.forEach((m) => b.writeMetadataIndex(m)));
  const summaryOffsetStart = BigInt(b.length);
  if (o.summaryOffsets) groups.forEach((g) => b.writeSummaryOffset(g));
  const hasSummary = summaryOffsetStart > summaryStart;
  const footerStart = b.length;
  b.writeFooter({ summaryStart: hasSummary ? summaryStart : 0n,
                  summaryOffsetStart: o.summaryOffsets && hasSummary ? summaryOffsetStart : 0n, summaryCrc: 0 });
  b.writeMagic();
  const out = Buffer.from(b.buffer);
  // summary_crc: summary start (or the Footer) through the Footer's summary_offset_start field.
  const crcFrom = hasSummary ? Number(summaryStart) : footerStart;
  out.writeUInt32LE(crc32(out.subarray(crcFrom, footerStart + 1 + 8 + 16)), footerStart + 1 + 8 + 16);
  return out;
}

function writerCombos() {
  const keys = ["useStatistics", "useSummaryOffsets", "repeatSchemas", "repeatChannels", "useAttachmentIndex",
                "useMetadataIndex"];
  const out = [];
  for (const useChunks of [true, false]) {
    const chunkKeys = useChunks ? ["useChunkIndex", "useMessageIndex"] : [];
    const all = [...keys, ...chunkKeys];
    for (let bits = 0; bits < 1 << all.length; bits++) {
      const writer = { useChunks };
      if (!useChunks) Object.assign(writer, { useChunkIndex: false, useMessageIndex: false });
      all.forEach((k, i) => (writer[k] = (bits & (1 << i)) !== 0));
      out.push(writer);
    }
  }
  return out;
}

function builderCombos() {
  const out = [];
  for (const layout of ["chunked", "mixed", "loose"]) {
    const chunky = layout !== "loose";
    for (const pad of [false, true])
      for (const stats of ["none", "full", "nocounts"])
        for (const sc of [0, 1, 2, 3])  // summary schemas / channels
          for (const messageIndex of chunky ? [false, true] : [false])
            for (const chunkIndex of chunky ? [false, true] : [false])
              for (const indexes of [false, true])
                out.push({ layout, pad, stats, summarySchemas: (sc & 1) !== 0, summaryChannels: (sc & 2) !== 0,
                           messageIndex, chunkIndex, attachmentIndex: indexes, metadataIndex: indexes,
                           summaryOffsets: indexes });
  }
  return out;
}

async function main() {
  const dir = process.argv[2];
  if (!dir) {
    console.error("usage: node reader_matrix.js <out dir>");
    process.exit(2);
  }
  await zstd.isLoaded;
  fs.rmSync(dir, { recursive: true, force: true });
  fs.mkdirSync(dir, { recursive: true });
  const content = makeContent();
  const used = content.channels.filter((c) => c.topic !== "/never").map((c) => c.topic);
  const files = [];
  const put = (name, bytes, entry) => {
    fs.writeFileSync(path.join(dir, `${name}.mcap`), bytes);
    files.push({ file: `${name}.mcap`, ...entry });
  };

  let n = 0;
  for (const writer of writerCombos()) {
    for (const zstdChunks of writer.useChunks ? [n % 2 === 0] : [false]) {
      const bytes = await writeWithMcapWriter(content, { writer, zstd: zstdChunks });
      const flags = Object.entries(writer).filter(([, v]) => v).map(([k]) => k.replace(/^use|^repeat/, "")).join("+");
      // McapWriter writes a channel into the data section only when it has a message, so /never
      // exists only in the summary; schemas/channels inside chunks count as absent from the summary.
      const topics = writer.repeatChannels ? [...used, "/never"] : used;
      const complete = writer.useStatistics && ((writer.repeatChannels && writer.repeatSchemas) || !writer.useChunks);
      put(`w${String(n).padStart(3, "0")}_${flags || "none"}${zstdChunks ? "_zstd" : ""}`, bytes,
          { writer: "McapWriter", options: { ...writer, zstd: zstdChunks }, expect: "ok", topics, expect_indexed: complete });
      n++;
    }
  }
  n = 0;
  for (const o of builderCombos()) {
    const bytes = writeWithRecordBuilder(content, o);
    const topics = o.summaryChannels ? [...used, "/never"] : used;
    const topLevel = o.layout === "loose";  // every used schema/channel record is outside chunks
    const complete = o.stats === "full" && (topLevel || (o.summaryChannels && o.summarySchemas));
    const tag = `${o.layout}${o.pad ? "_pad" : ""}_stats-${o.stats}${o.summarySchemas ? "_S" : ""}${o.summaryChannels ? "_C" : ""}` +
                `${o.messageIndex ? "_MI" : ""}${o.chunkIndex ? "_CI" : ""}${o.attachmentIndex ? "_idx+offsets" : ""}`;
    put(`b${String(n).padStart(3, "0")}_${tag}`, bytes, { writer: "McapRecordBuilder", options: o, expect: "ok", topics,
                                                        expect_indexed: complete });
    n++;
  }

  // Summary gaps and errors a reader must notice (never fewer messages without an error).
  const full = { layout: "mixed", pad: true, stats: "full", summarySchemas: true, summaryChannels: true, messageIndex: true,
                 chunkIndex: true, attachmentIndex: true, metadataIndex: true, summaryOffsets: true };
  const all = [...used, "/never"];
  put("x_chunk_index_missing", writeWithRecordBuilder(content, { ...full, dropChunkIndex: true }),
      { writer: "McapRecordBuilder", options: { note: "one ChunkIndex left out of the summary" }, expect: "ok", topics: all,
        expect_indexed: true });
  put("x_stats_chunk_count_wrong", writeWithRecordBuilder(content, { ...full, statsWrong: "chunk_count" }),
      { writer: "McapRecordBuilder", options: { note: "Statistics chunk_count one short" }, expect: "ok", topics: all,
        expect_indexed: false });
  put("x_stats_understated", writeWithRecordBuilder(content, { ...full, statsWrong: "understate" }),
      { writer: "McapRecordBuilder", options: { note: "Statistics count one message less" }, expect: "read_error", topics: all });
  put("x_chunk_time_lie", writeWithRecordBuilder(content, { ...full, chunkTimeLie: true }),
      { writer: "McapRecordBuilder", options: { note: "a Chunk header hides its earliest messages" }, expect: "error", topics: all });
  // The case of issue 11 item 7 under a fixed name (the `mpar_bag info` ctest reads it):
  // Statistics in the summary, but no Schema, Channel or ChunkIndex records there.
  put("i_stats_only_summary", writeWithRecordBuilder(content, { ...full, stats: "full", summarySchemas: false,
                                                                summaryChannels: false, chunkIndex: false }),
      { writer: "McapRecordBuilder", options: { note: "summary: Statistics only" }, expect: "ok", topics: used,
        expect_indexed: false });
  const good = await writeWithMcapWriter(content, { writer: {}, zstd: false });
  const dataEnd = Number(good.readBigUInt64LE(good.length - 8 - 20)) - 13;  // DataEnd is 13 bytes
  for (const frac of [0.3, 0.6]) {
    const cut = Math.floor(good.length * frac);
    if (cut >= dataEnd) throw new Error(`cut ${cut} is not inside the data section (DataEnd at ${dataEnd})`);
    put(`x_truncated_${Math.round(frac * 100)}`, good.subarray(0, cut),
        { writer: "McapWriter", options: { note: `cut at ${frac} of the file, inside the data section` }, expect: "error",
          topics: all });
  }
  // Cut inside the summary: the data section is whole, so every message must still be read.
  put("x_truncated_summary", good.subarray(0, dataEnd + 13 + 20),
      { writer: "McapWriter", options: { note: "cut 20 bytes into the summary" }, expect: "ok", topics: used,
        expect_indexed: false });

  // Empty files: no messages, no attachments, no metadata.
  const emptyContent = { ...content, messages: [], attachments: [], metadata: [] };
  put("e_writer_default", await writeWithMcapWriter(emptyContent, { writer: {} }),
      { writer: "McapWriter", options: {}, expect: "ok", empty: true, topics: all,
        expect_indexed: true });
  put("e_writer_bare", await writeWithMcapWriter(emptyContent, {
    writer: { useStatistics: false, repeatSchemas: false, repeatChannels: false, useChunkIndex: false, useAttachmentIndex: false,
              useMetadataIndex: false, useSummaryOffsets: false } }),
      { writer: "McapWriter", options: { note: "no summary" }, expect: "ok", empty: true, topics: [], expect_indexed: false });
  put("e_builder_padded_stats", writeWithRecordBuilder(emptyContent, { ...full, layout: "loose", summarySchemas: false, summaryChannels: false }),
      { writer: "McapRecordBuilder", options: { note: "padded, Statistics only" }, expect: "ok", empty: true, topics: [],
        expect_indexed: true });

  const manifest = {
    generator: "tests/mcap_interop/reader_matrix.js",
    expected: expectedOf(content, { topics: all }),
    window: { start: String(BASE + 20000n), end: String(BASE + 60000n), topics: ["/alpha", "/schemaless"] },
    files,
  };
  fs.writeFileSync(path.join(dir, "manifest.json"), JSON.stringify(manifest, null, 1));
  console.log(`reader_matrix: wrote ${files.length} files into ${dir}`);
}

main().catch((e) => {
  console.error(`reader_matrix: ${e.stack}`);
  process.exit(1);
});
