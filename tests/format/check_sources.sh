#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Every C/C++ source follows .clang-format, and every source file (C/C++, IDL, CMake, shell,
# Python, JavaScript) carries an SPDX licence line in its first three lines.
#   tests/format/check_sources.sh <repository root> [clang-format executable]
# Prints each offending file with the rule; exits 1 if there is one.
set -uo pipefail
root="${1:?usage: check_sources.sh <repository root> [clang-format]}"
clang_format="${2:-clang-format}"
cd "$root"
list() {
  if [ -d .git ] && command -v git >/dev/null; then git ls-files "$@"; else
    find components tests idl -type f | grep -v node_modules; fi
}
status=0
mapfile -t cxx < <(list | grep -E '\.(c|cc|cpp|h|hpp)$' | grep -v '/node_modules/')
mapfile -t other < <(list | grep -E '(CMakeLists\.txt|\.cmake|\.sh|\.py|\.js|\.idl|\.in)$' | grep -v '/node_modules/')
for f in "${cxx[@]}" "${other[@]}"; do
  [ -f "$f" ] || continue
  if ! head -n 3 "$f" | grep -q 'SPDX-License-Identifier: Apache-2.0'; then
    echo "$f: no 'SPDX-License-Identifier: Apache-2.0' line in its first three lines"
    status=1
  fi
done
if command -v "$clang_format" >/dev/null; then
  for f in "${cxx[@]}"; do
    [ -f "$f" ] || continue
    if ! "$clang_format" --style=file --dry-run --Werror "$f" >/dev/null 2>&1; then
      echo "$f: not formatted as .clang-format says (run: $clang_format -i $f)"
      status=1
    fi
  done
else
  echo "check_sources: $clang_format not found: formatting not checked" >&2
  status=1
fi
[ $status -eq 0 ] && echo "check_sources: ${#cxx[@]} C/C++ files formatted, $(( ${#cxx[@]} + ${#other[@]} )) files with SPDX lines"
exit $status
