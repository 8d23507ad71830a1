// SPDX-License-Identifier: Apache-2.0
// What every interop test file needs: the interop tool's path (from MPAR_BAG_INTEROP_TOOL) and a
// scratch folder of its own, removed after the file's tests.
"use strict";

const { after } = require("node:test");
const fs = require("node:fs");
const os = require("node:os");
const path = require("node:path");

function interopEnv(prefix) {
  const tool = process.env.MPAR_BAG_INTEROP_TOOL;
  if (!tool || !fs.existsSync(tool)) {
    throw new Error("set MPAR_BAG_INTEROP_TOOL to the mpar_bag_interop_tool executable");
  }
  const work = fs.mkdtempSync(path.join(os.tmpdir(), prefix));
  after(() => fs.rmSync(work, { recursive: true, force: true }));
  return { TOOL: tool, WORK: work };
}

module.exports = { interopEnv };
