#!/usr/bin/env bash
# Runs the MCAP interop tests: our writer/reader against @mcap/core + @foxglove/rosmsg2-serialization.
#   tests/mcap_interop/run.sh <path to mpar_bag_interop_tool>
# Installs the pinned npm packages (package-lock.json) on first use.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
tool="${1:?usage: run.sh <mpar_bag_interop_tool>}"
tool="$(cd "$(dirname "$tool")" && pwd)/$(basename "$tool")"
if [ ! -d "$here/node_modules/@mcap/core" ]; then
  (cd "$here" && npm ci --no-audit --no-fund --loglevel=error)
fi
cd "$here"
MPAR_BAG_INTEROP_TOOL="$tool" exec node --test interop.test.js
