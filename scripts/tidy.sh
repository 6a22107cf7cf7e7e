#!/usr/bin/env bash
# Runs the clang-tidy checks of .clang-tidy over Talus's own C++ (not the generated IDL code,
# not the tests: their gtest macros trip the bug-prone checks by design).
#   scripts/tidy.sh BUILD_DIR             every production source (~12 min on 2 cores)
#   scripts/tidy.sh BUILD_DIR --changed [REV]   only the .cpp files changed since REV (default HEAD)
# Exit 0 when every file passes; the findings otherwise, file:line first.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${1:?usage: scripts/tidy.sh BUILD_DIR [--changed [REV]]}"
shift
command -v run-clang-tidy >/dev/null || {
  echo "tidy: run-clang-tidy not found; install the Debian package clang-tidy" >&2
  exit 2
}
[[ -f "$BUILD_DIR/compile_commands.json" ]] || {
  echo "tidy: $BUILD_DIR/compile_commands.json missing: configure first (./talus setup)" >&2
  exit 2
}
cd "$ROOT"
if [[ "${1:-}" == "--changed" ]]; then
  mapfile -t files < <(git diff --name-only "${2:-HEAD}" -- '*.cpp' | grep -v '^tests/\|^idl/' || true)
  mapfile -t -O "${#files[@]}" files < <(git ls-files --others --exclude-standard -- '*.cpp' | grep -v '^tests/\|^idl/' || true)
else
  mapfile -t files < <(git ls-files -- '*.cpp' | grep -v '^tests/\|^idl/')
fi
[[ ${#files[@]} -eq 0 ]] && { echo "tidy: no C++ sources to check"; exit 0; }
echo "tidy: ${#files[@]} file(s), $(nproc) job(s)" >&2
log="$(mktemp)"
trap 'rm -f "$log"' EXIT
rc=0
run-clang-tidy -p "$BUILD_DIR" -j "$(nproc)" -quiet "${files[@]/#/$ROOT/}" >"$log" 2>&1 || rc=$?
# Keep the findings (file:line: error/warning and the lines that show them), not the
# per-file "N warnings generated" noise from system headers.
grep -v -E '^[0-9]+ warnings? (and [0-9]+ errors? )?generated\.$|^Suppressed [0-9]+ warnings|^Use -header-filter|^clang-tidy-[0-9]+ |^Running clang-tidy' "$log" | sed 's/\x1b\[[0-9;]*m//g' || true
if [[ $rc -eq 0 ]]; then echo "tidy: ${#files[@]} file(s) pass" >&2; else echo "tidy: findings above" >&2; fi
exit "$rc"
