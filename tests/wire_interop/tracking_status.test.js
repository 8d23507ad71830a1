// SPDX-License-Identifier: Apache-2.0
// mpar_msgs/TrackingStatus on the wire, checked against a reference ROS 2 CDR stack
// (@foxglove/rosmsg parses the .msg text below, written here from docs/wire_contract.md and not
// from MPAR's code; @foxglove/rosmsg2-serialization encodes and decodes it). MPAR's side is its
// generated type (tracking_status_cdr). Both directions, every field, and the state constants.
//   TRACKING_STATUS_CDR=<build>/bin/tracking_status_cdr node --test tests/wire_interop/
"use strict";

const { test, after } = require("node:test");
const assert = require("node:assert/strict");
const fs = require("node:fs");
const os = require("node:os");
const path = require("node:path");
const { execFileSync } = require("node:child_process");
const { parse } = require("@foxglove/rosmsg");
const { MessageReader, MessageWriter } = require("@foxglove/rosmsg2-serialization");

const TOOL = process.env.TRACKING_STATUS_CDR;
if (!TOOL || !fs.existsSync(TOOL)) throw new Error("set TRACKING_STATUS_CDR to the tracking_status_cdr executable");
const WORK = fs.mkdtempSync(path.join(os.tmpdir(), "mpar_wire_interop_"));
after(() => fs.rmSync(WORK, { recursive: true, force: true }));

const SEP = "=".repeat(80);
const DEFINITION =
  "uint8 STATE_OK=0\nuint8 STATE_DEGRADED=1\nuint8 STATE_LOST=2\n" +
  "std_msgs/Header header\nuint8 state\nstring reason\nstring method\nuint32 features_used\n" +
  "float64 reprojection_rms_px\nfloat64 processing_time_ms\ngeometry_msgs/Pose world_camera\n" +
  "geometry_msgs/Pose world_projector\nfloat64[36] covariance\nfloat64 registration_rmse_m\n" +
  `${SEP}\nMSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n` +
  `${SEP}\nMSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n` +
  `${SEP}\nMSG: geometry_msgs/Pose\nPoint position\nQuaternion orientation\n` +
  `${SEP}\nMSG: geometry_msgs/Point\nfloat64 x\nfloat64 y\nfloat64 z\n` +
  `${SEP}\nMSG: geometry_msgs/Quaternion\nfloat64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n`;
const DEFINITIONS = parse(DEFINITION, { ros2: true });

// The values tracking_status_cdr's sample() writes, stated here on their own.
function covariance() {
  return Array.from({ length: 36 }, (_, i) => (i % 7 === 0 ? 1e-6 * (i + 1) : 0));
}
const SAMPLE = {
  header: { stamp: { sec: 1700000000, nanosec: 123456789 }, frame_id: "world" },
  state: 1,
  reason: "icp: inlier ratio 0.48 < 0.5",
  method: "icp_point_to_plane",
  features_used: 5321,
  reprojection_rms_px: 0,
  processing_time_ms: 7.25,
  world_camera: { position: { x: 1.5, y: -0.25, z: 2 }, orientation: { x: 0, y: 0, z: 0, w: 1 } },
  world_projector: { position: { x: 1.6, y: 0, z: 0 }, orientation: { x: 0, y: 0, z: 1, w: 0 } },
  covariance: covariance(),
  registration_rmse_m: 0.00375,
};

function closeTo(actual, expected, what) {
  assert.ok(Math.abs(actual - expected) <= 1e-15 * Math.max(1, Math.abs(expected)), `${what}: ${actual} != ${expected}`);
}

test("the state constants parse with the values MPAR's generated type has", () => {
  const root = DEFINITIONS[0];
  const constants = Object.fromEntries(root.definitions.filter((d) => d.isConstant).map((d) => [d.name, d.value]));
  assert.deepEqual(constants, { STATE_OK: 0, STATE_DEGRADED: 1, STATE_LOST: 2 });
  const file = path.join(WORK, "probe.cdr");
  execFileSync(TOOL, ["write", file]);
  const fromTool = JSON.parse(execFileSync(TOOL, ["read", file], { encoding: "utf8" }));
  assert.deepEqual(fromTool.constants, constants);
});

test("MPAR's TrackingStatus decodes field by field with the reference reader", () => {
  const file = path.join(WORK, "from_mpar.cdr");
  execFileSync(TOOL, ["write", file]);
  const msg = new MessageReader(DEFINITIONS).readMessage(fs.readFileSync(file));
  assert.deepEqual(msg.header, SAMPLE.header);
  for (const k of ["state", "reason", "method", "features_used"]) assert.equal(msg[k], SAMPLE[k], k);
  for (const k of ["reprojection_rms_px", "processing_time_ms", "registration_rmse_m"]) closeTo(msg[k], SAMPLE[k], k);
  assert.deepEqual(msg.world_camera, SAMPLE.world_camera);
  assert.deepEqual(msg.world_projector, SAMPLE.world_projector);
  assert.equal(msg.covariance.length, 36);
  SAMPLE.covariance.forEach((c, i) => closeTo(msg.covariance[i], c, `covariance[${i}]`));
});

test("a reference-written TrackingStatus decodes field by field with MPAR's type", () => {
  const other = { ...SAMPLE, state: 2, reason: "lost: 0 tags", registration_rmse_m: 0.0125, features_used: 0 };
  const file = path.join(WORK, "from_reference.cdr");
  fs.writeFileSync(file, new MessageWriter(DEFINITIONS).writeMessage(other));
  const msg = JSON.parse(execFileSync(TOOL, ["read", file], { encoding: "utf8" }));
  assert.equal(msg.stamp_sec, other.header.stamp.sec);
  assert.equal(msg.stamp_nanosec, other.header.stamp.nanosec);
  assert.equal(msg.frame_id, other.header.frame_id);
  for (const k of ["state", "reason", "method", "features_used"]) assert.equal(msg[k], other[k], k);
  for (const k of ["reprojection_rms_px", "processing_time_ms", "registration_rmse_m"]) closeTo(msg[k], other[k], k);
  assert.deepEqual(msg.world_camera, other.world_camera);
  assert.deepEqual(msg.world_projector, other.world_projector);
  other.covariance.forEach((c, i) => closeTo(msg.covariance[i], c, `covariance[${i}]`));
});

test("a message of the old layout (no registration_rmse_m) is refused, not misread", () => {
  const old = parse(DEFINITION.replace("float64 registration_rmse_m\n", ""), { ros2: true });
  const file = path.join(WORK, "old_layout.cdr");
  fs.writeFileSync(file, new MessageWriter(old).writeMessage(SAMPLE));
  assert.throws(() => execFileSync(TOOL, ["read", file], { stdio: "pipe" }));
});
