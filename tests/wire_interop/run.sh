#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Runs the wire interop tests with the npm packages of tests/mcap_interop (installed there on first use).
#   tests/wire_interop/run.sh <path to tracking_status_cdr>
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
modules="$here/../mcap_interop"
if [ ! -d "$modules/node_modules/@foxglove/rosmsg2-serialization" ]; then
  (cd "$modules" && npm ci --no-audit --no-fund --loglevel=error)
fi
tool="$(cd "$(dirname "${1:?usage: run.sh <tracking_status_cdr>}")" && pwd)/$(basename "$1")"
cd "$here"
NODE_PATH="$modules/node_modules" TRACKING_STATUS_CDR="$tool" exec node --test tracking_status.test.js
