// SPDX-License-Identifier: Apache-2.0
// The deterministic sample content shared with components/bag/test/sample_bag.cpp: both sides
// compute every field from the frame number, so each can check what the other wrote.
"use strict";

const T0_NS = 1700000000000000000n;
const PERIOD_NS = 33333333n;
const FRAMES = 30;

const IMAGE_TOPIC = "/camera/image_raw";
const TF_TOPIC = "/tf";
const CLOUD_TOPIC = "/camera/depth/points";

// Our own .msg texts (written independently of the C++ table) in rosbag2's ros2msg layout.
const SEP = "=".repeat(80);
const TIME = "int32 sec\nuint32 nanosec\n";
const HEADER = "builtin_interfaces/Time stamp\nstring frame_id\n";
const DEFINITIONS = {
  "sensor_msgs/msg/Image":
    "std_msgs/Header header\nuint32 height\nuint32 width\nstring encoding\nuint8 is_bigendian\n" +
    "uint32 step\nuint8[] data\n" +
    `\n${SEP}\nMSG: std_msgs/Header\n${HEADER}\n${SEP}\nMSG: builtin_interfaces/Time\n${TIME}`,
  "tf2_msgs/msg/TFMessage":
    "geometry_msgs/TransformStamped[] transforms\n" +
    `\n${SEP}\nMSG: geometry_msgs/TransformStamped\nstd_msgs/Header header\nstring child_frame_id\nTransform transform\n` +
    `\n${SEP}\nMSG: geometry_msgs/Transform\nVector3 translation\nQuaternion rotation\n` +
    `\n${SEP}\nMSG: geometry_msgs/Quaternion\nfloat64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n` +
    `\n${SEP}\nMSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n` +
    `\n${SEP}\nMSG: std_msgs/Header\n${HEADER}\n${SEP}\nMSG: builtin_interfaces/Time\n${TIME}`,
  "sensor_msgs/msg/PointCloud2":
    "std_msgs/Header header\nuint32 height\nuint32 width\nPointField[] fields\nbool is_bigendian\n" +
    "uint32 point_step\nuint32 row_step\nuint8[] data\nbool is_dense\n" +
    `\n${SEP}\nMSG: sensor_msgs/PointField\nuint8 INT8 = 1\nuint8 UINT8 = 2\nuint8 INT16 = 3\n` +
    "uint8 UINT16 = 4\nuint8 INT32 = 5\nuint8 UINT32 = 6\nuint8 FLOAT32 = 7\nuint8 FLOAT64 = 8\n" +
    "string name\nuint32 offset\nuint8 datatype\nuint32 count\n" +
    `\n${SEP}\nMSG: std_msgs/Header\n${HEADER}\n${SEP}\nMSG: builtin_interfaces/Time\n${TIME}`,
};
const TOPIC_TYPES = {
  [IMAGE_TOPIC]: "sensor_msgs/msg/Image",
  [TF_TOPIC]: "tf2_msgs/msg/TFMessage",
  [CLOUD_TOPIC]: "sensor_msgs/msg/PointCloud2",
};

function stampNs(frame) {
  return T0_NS + BigInt(frame) * PERIOD_NS;
}
function stamp(frame) {
  const ns = stampNs(frame);
  return { sec: Number(ns / 1000000000n), nanosec: Number(ns % 1000000000n) };
}
// Log time offsets: image at the stamp, tf 1 us later, cloud 2 us later (as the C++ sample).
const LOG_OFFSET_NS = { [IMAGE_TOPIC]: 0n, [TF_TOPIC]: 1000n, [CLOUD_TOPIC]: 2000n };

function imageData(frame) {
  const d = new Uint8Array(144);
  for (let i = 0; i < d.length; i++) d[i] = (7 * i + frame) & 0xff;
  return d;
}
function cloudPoints(frame) {
  const f = new Float32Array(36);
  for (let i = 0; i < 12; i++) {
    f[3 * i] = Math.fround(Math.fround(0.1) * i);
    f[3 * i + 1] = Math.fround(Math.fround(-0.05) * i);
    f[3 * i + 2] = Math.fround(1 + Math.fround(Math.fround(0.001) * frame));
  }
  return f;
}

function message(topic, frame) {
  if (topic === IMAGE_TOPIC) {
    return {
      header: { stamp: stamp(frame), frame_id: "camera_optical_frame" },
      height: 6, width: 8, encoding: "bgr8", is_bigendian: 0, step: 24, data: imageData(frame),
    };
  }
  if (topic === TF_TOPIC) {
    return {
      transforms: [
        {
          header: { stamp: stamp(frame), frame_id: "world" },
          child_frame_id: "camera_optical_frame",
          transform: { translation: { x: 0.01 * frame, y: -0.5, z: 1.25 }, rotation: { x: 0, y: 0, z: 0.6, w: 0.8 } },
        },
        {
          header: { stamp: stamp(frame), frame_id: "camera_optical_frame" },
          child_frame_id: "projector_optical_frame",
          transform: { translation: { x: 0.1, y: 0, z: 0 }, rotation: { x: 0, y: 0, z: 0, w: 1 } },
        },
      ],
    };
  }
  if (topic === CLOUD_TOPIC) {
    const pts = cloudPoints(frame);
    return {
      header: { stamp: stamp(frame), frame_id: "depth_optical_frame" },
      height: 3, width: 4,
      fields: ["x", "y", "z"].map((name, k) => ({ name, offset: 4 * k, datatype: 7, count: 1 })),
      is_bigendian: false, point_step: 12, row_step: 48,
      data: new Uint8Array(pts.buffer), is_dense: true,
    };
  }
  throw new Error(`unknown topic ${topic}`);
}

// Frame number from a decoded header stamp; throws if off the frame grid.
function frameOf(header) {
  const ns = BigInt(header.stamp.sec) * 1000000000n + BigInt(header.stamp.nanosec);
  if (ns < T0_NS || (ns - T0_NS) % PERIOD_NS !== 0n) throw new Error(`stamp ${ns} off the frame grid`);
  return Number((ns - T0_NS) / PERIOD_NS);
}

// Compares a decoded message with the formulas: returns "" or what differs.
function check(topic, decoded) {
  const head = topic === TF_TOPIC ? decoded.transforms[0].header : decoded.header;
  const frame = frameOf(head);
  const want = message(topic, frame);
  if (topic === CLOUD_TOPIC) {
    // Points compared as float32 values with a tolerance, not as bytes.
    const w = new Float32Array(want.data.buffer.slice(0));
    const g = decoded.data;
    if (!(g instanceof Uint8Array) || g.length !== want.data.length) return { frame, diff: "cloud data length" };
    const gf = new Float32Array(g.slice().buffer);
    for (let i = 0; i < w.length; i++) {
      if (Math.abs(w[i] - gf[i]) > 1e-6) return { frame, diff: `cloud point value ${i}` };
    }
    want.data = decoded.data;
  }
  const diff = compare(want, decoded, topic);
  return { frame, diff };
}

function compare(want, got, path) {
  if (want instanceof Uint8Array) {
    if (!(got instanceof Uint8Array) || got.length !== want.length) return `${path}: length`;
    for (let i = 0; i < want.length; i++) if (want[i] !== got[i]) return `${path}[${i}]`;
    return "";
  }
  if (Array.isArray(want)) {
    if (!Array.isArray(got) || got.length !== want.length) return `${path}: array length`;
    for (let i = 0; i < want.length; i++) {
      const d = compare(want[i], got[i], `${path}[${i}]`);
      if (d) return d;
    }
    return "";
  }
  if (typeof want === "object") {
    for (const k of Object.keys(want)) {
      const d = compare(want[k], got[k], `${path}.${k}`);
      if (d) return d;
    }
    return "";
  }
  if (typeof want === "number" && typeof got === "number") {
    return Math.abs(want - got) <= 1e-12 * Math.max(1, Math.abs(want)) ? "" : `${path}: ${got} != ${want}`;
  }
  return want === got || Number(want) === Number(got) ? "" : `${path}: ${got} != ${want}`;
}

module.exports = {
  T0_NS, PERIOD_NS, FRAMES, IMAGE_TOPIC, TF_TOPIC, CLOUD_TOPIC, DEFINITIONS, TOPIC_TYPES,
  LOG_OFFSET_NS, stampNs, message, check,
};
