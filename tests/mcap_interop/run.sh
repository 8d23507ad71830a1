#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Runs the MCAP interop tests: our writer/reader against @mcap/core + @foxglove/rosmsg2-serialization.
#   tests/mcap_interop/run.sh <path to mpar_bag_interop_tool>
# or rewrites a bag with the reference stack only (the foreign bag test_foreign_bag plays):
#   tests/mcap_interop/run.sh --rewrite <in.mcap> <out.mcap>
# or writes the foreign-writer corpus of the reader test (test_mcap_reader_matrix):
#   tests/mcap_interop/run.sh --reader-matrix <out dir>
# Installs the pinned npm packages (package-lock.json) on first use.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
usage="usage: run.sh <mpar_bag_interop_tool> | run.sh --rewrite <in.mcap> <out.mcap> | run.sh --reader-matrix <out dir>"
arg="${1:?$usage}"
if [ ! -d "$here/node_modules/@mcap/core" ] || [ ! -d "$here/node_modules/yaml" ]; then
  (cd "$here" && npm ci --no-audit --no-fund --loglevel=error)
fi
if [ "$arg" = "--reader-matrix" ]; then
  exec node "$here/reader_matrix.js" "${2:?$usage}"
fi
if [ "$arg" = "--rewrite" ]; then
  in="${2:?$usage}"
  out="${3:?$usage}"
  mkdir -p "$(dirname "$out")"
  exec node "$here/rewrite_foreign.js" "$in" "$out"
fi
tool="$(cd "$(dirname "$arg")" && pwd)/$(basename "$arg")"
cd "$here"
MPAR_BAG_INTEROP_TOOL="$tool" exec node --test interop.test.js rosbag2_metadata.test.js
