#!/usr/bin/env bash
# Builds the dashboard page into the build tree (CMake target talus_dashboard_web):
#   build.sh <source dir> <work dir> <output dir>
# npm ci (from package-lock.json, only when the lock changed) into <work dir>, then esbuild
# bundles src/main.ts (+ uPlot) into <output dir>/app.js next to index.html and app.css.
# No network at run time: the page and everything it loads are served by talus-dashboard.
set -euo pipefail
SRC="$1"; WORK="$2"; OUT="$3"
command -v node >/dev/null || { echo "node not found: install the Debian packages nodejs and npm (./talus setup)"; exit 1; }
command -v npm >/dev/null || { echo "npm not found: install the Debian package npm (./talus setup)"; exit 1; }
mkdir -p "$WORK" "$OUT"
cp "$SRC/package.json" "$SRC/package-lock.json" "$SRC/build.mjs" "$WORK/"
if ! cmp -s "$SRC/package-lock.json" "$WORK/node_modules/.talus-lock" 2>/dev/null; then
  (cd "$WORK" && npm ci --no-audit --no-fund --loglevel=error)
  cp "$SRC/package-lock.json" "$WORK/node_modules/.talus-lock"
fi
cd "$WORK" && node build.mjs "$SRC/src" "$OUT"
