// SPDX-License-Identifier: Apache-2.0
// What rosbag2 (Jazzy) readers expect in a bag recorded by MPAR (components/bag Recording):
// the `rosbag2` Metadata record with `serialized_metadata` (BagMetadata YAML, version 9), its
// MetadataIndex in the summary, and `offered_qos_profiles` + `topic_type_hash` channel metadata.
// Read back with the reference TypeScript reader (@mcap/core, stream and indexed) and an
// independent YAML parser (yaml); the numbers are checked against the MCAP summary.
//   MPAR_BAG_INTEROP_TOOL=<build>/bin/mpar_bag_interop_tool node --test tests/mcap_interop/
"use strict";

const { test } = require("node:test");
const assert = require("node:assert/strict");
const fs = require("node:fs");
const path = require("node:path");
const { execFileSync } = require("node:child_process");
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const { loadDecompressHandlers } = require("@mcap/support");
const YAML = require("yaml");
const sample = require("./sample.js");

const { TOOL, WORK } = require("./test_env.js").interopEnv("mpar_rosbag2_metadata_");

// RIHS01 hashes published by ROS 2 for these types (sources: components/bag/test/type_hash_test.cpp).
const PUBLISHED_HASH = {
  "sensor_msgs/msg/Image": "RIHS01_d31d41a9a4c4bc8eae9be757b0beed306564f7526c88ea6a4588fb9582527d47",
  "tf2_msgs/msg/TFMessage": "RIHS01_e369d0f05a23ae52508854b66f6aa0437f3449d652e8cbf22d5abe85d020f087",
  "sensor_msgs/msg/PointCloud2": "RIHS01_9198cabf7da3796ae6fe19c4cb3bdd3525492988c70522628af5daa124bae2b5",
};
// rmw policy names by enum value, to compare the channel's numeric QoS with the YAML's names.
const NAMES = {
  history: ["system_default", "keep_last", "keep_all", "unknown"],
  reliability: ["system_default", "reliable", "best_effort", "unknown"],
  durability: ["system_default", "transient_local", "volatile", "unknown"],
  liveliness: ["system_default", "automatic", null, "manual_by_topic", "unknown"],
};
// rosbag2_storage's YAML::convert<BagMetadata>::encode order.
const BAG_KEYS = ["version", "storage_identifier", "duration", "starting_time", "message_count",
  "topics_with_message_count", "compression_format", "compression_mode", "relative_file_paths", "files",
  "custom_data", "ros_distro"];
const QOS_KEYS = ["history", "depth", "reliability", "durability", "deadline", "lifespan", "liveliness",
  "liveliness_lease_duration", "avoid_ros_namespace_conventions"];

function fileReadable(buf) {
  return {
    size: async () => BigInt(buf.length),
    read: async (offset, size) => buf.subarray(Number(offset), Number(offset + size)),
  };
}

test("a Recording carries the rosbag2 metadata record, its index and the channel metadata", async () => {
  const file = path.join(WORK, "recording_0.mcap");
  execFileSync(TOOL, ["write-recording", file]);
  const buf = fs.readFileSync(file);
  const decompressHandlers = await loadDecompressHandlers();

  // Stream reader: the record itself, in the data section.
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(buf);
  const records = [];
  for (let r; (r = stream.nextRecord()); ) records.push(r);
  assert.ok(stream.done());
  const metas = records.filter((r) => r.type === "Metadata");
  assert.equal(metas.length, 1, "one Metadata record");
  assert.equal(metas[0].name, "rosbag2");
  assert.deepEqual([...metas[0].metadata.keys()], ["serialized_metadata"]);
  const text = metas[0].metadata.get("serialized_metadata");

  // Indexed reader: the same record through the summary's MetadataIndex.
  const reader = await McapIndexedReader.Initialize({ readable: fileReadable(buf), decompressHandlers });
  assert.equal(reader.metadataIndexes.length, 1);
  assert.equal(reader.metadataIndexes[0].name, "rosbag2");
  const viaIndex = [];
  for await (const m of reader.readMetadata({ name: "rosbag2" })) viaIndex.push(m);
  assert.equal(viaIndex.length, 1);
  assert.equal(viaIndex[0].metadata.get("serialized_metadata"), text);
  const st = reader.statistics;
  assert.equal(st.metadataCount, 1);

  // Channel metadata: exactly the two keys rosbag2 writes, the hash as ROS 2 publishes it.
  const channels = [...reader.channelsById.values()];
  assert.equal(channels.length, 3);
  for (const ch of channels) {
    assert.deepEqual([...ch.metadata.keys()].sort(), ["offered_qos_profiles", "topic_type_hash"], ch.topic);
    const type = reader.schemasById.get(ch.schemaId).name;
    assert.equal(type, sample.TOPIC_TYPES[ch.topic]);
    assert.match(ch.metadata.get("topic_type_hash"), /^RIHS01_[0-9a-f]{64}$/);
    assert.equal(ch.metadata.get("topic_type_hash"), PUBLISHED_HASH[type], ch.topic);
  }

  // serialized_metadata: BagMetadata version 9, numbers agreeing with the MCAP summary.
  const doc = YAML.parseDocument(text, { intAsBigInt: true });
  assert.equal(doc.errors.length, 0, String(doc.errors));
  const bag = doc.toJS();
  assert.deepEqual(Object.keys(bag), BAG_KEYS);
  assert.equal(bag.version, 9n);
  assert.equal(bag.storage_identifier, "mcap");
  assert.equal(bag.message_count, st.messageCount);
  assert.equal(bag.message_count, BigInt(3 * sample.FRAMES));
  assert.equal(bag.starting_time.nanoseconds_since_epoch, st.messageStartTime);
  assert.equal(bag.duration.nanoseconds, st.messageEndTime - st.messageStartTime);
  assert.equal(bag.compression_format, "");
  assert.equal(bag.compression_mode, "");
  assert.deepEqual(bag.relative_file_paths, ["recording_0.mcap"]);
  assert.equal(bag.files.length, 1);
  assert.equal(bag.files[0].path, "recording_0.mcap");
  assert.equal(bag.files[0].message_count, st.messageCount);
  assert.equal(bag.files[0].starting_time.nanoseconds_since_epoch, st.messageStartTime);
  assert.equal(bag.files[0].duration.nanoseconds, st.messageEndTime - st.messageStartTime);
  assert.deepEqual(bag.custom_data, { recorded_by: "mpar_bag_interop_tool" });
  assert.equal(bag.ros_distro, "jazzy");

  assert.equal(bag.topics_with_message_count.length, channels.length);
  for (const entry of bag.topics_with_message_count) {
    const tm = entry.topic_metadata;
    assert.deepEqual(Object.keys(tm), ["name", "type", "serialization_format", "offered_qos_profiles",
      "type_description_hash"]);
    const ch = channels.find((c) => c.topic === tm.name);
    assert.ok(ch, tm.name);
    assert.equal(tm.type, reader.schemasById.get(ch.schemaId).name);
    assert.equal(tm.serialization_format, ch.messageEncoding);
    assert.equal(tm.type_description_hash, ch.metadata.get("topic_type_hash"));
    assert.equal(entry.message_count, st.channelMessageCounts.get(ch.id));
    // Version 9 writes the profiles as maps with named policies; the channel keeps the numeric
    // (Humble-readable) form. Both must describe the same profile.
    const offered = YAML.parse(ch.metadata.get("offered_qos_profiles"), { intAsBigInt: true });
    assert.equal(tm.offered_qos_profiles.length, offered.length);
    tm.offered_qos_profiles.forEach((q, i) => {
      assert.deepEqual(Object.keys(q), QOS_KEYS);
      for (const policy of Object.keys(NAMES)) {
        assert.equal(q[policy], NAMES[policy][Number(offered[i][policy])], `${tm.name} ${policy}`);
      }
      assert.equal(q.depth, offered[i].depth);
      assert.deepEqual(q.deadline, offered[i].deadline);
      assert.deepEqual(q.deadline, { sec: 9223372036n, nsec: 854775807n }); // RMW_DURATION_INFINITE
      assert.equal(q.avoid_ros_namespace_conventions, false);
    });
    assert.equal(tm.offered_qos_profiles[0].reliability, tm.name === sample.TF_TOPIC ? "reliable" : "best_effort");
  }
});
