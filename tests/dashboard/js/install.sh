#!/usr/bin/env bash
# install.sh <source js dir> <work dir>: the test drivers and their node packages in the build tree.
set -euo pipefail
SRC="$1"; WORK="$2"
command -v node >/dev/null || { echo "node not found: install the Debian packages nodejs and npm (./talus setup)"; exit 1; }
mkdir -p "$WORK"
cp "$SRC/package.json" "$SRC/package-lock.json" "$SRC"/*.mjs "$WORK/"
if ! cmp -s "$SRC/package-lock.json" "$WORK/node_modules/.talus-lock" 2>/dev/null; then
  (cd "$WORK" && npm ci --no-audit --no-fund --loglevel=error)
fi
cp "$SRC/package-lock.json" "$WORK/node_modules/.talus-lock"
