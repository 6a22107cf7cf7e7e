#!/usr/bin/env bash
# ctest: a trial recorded from live topics, checked by independent readers.
#   run_check.sh <bin dir> <work dir>
# 1. installs the node packages when missing (npm ci, from package-lock.json) into <work dir>
# 2. talus-contract-probe publishes every contract; talus-record records them (real
#    processes, real DDS, a domain of its own)
# 3. check_mcap.mjs reads the file with @mcap/core + @foxglove/omgidl-* and compares every
#    field with talus-record-expected's JSON; also on lz4 and uncompressed copies
# 4. check_sim_mcap.mjs: a talus-sim --rig recording, decoded and compared with its CSV
set -euo pipefail
BIN="$1"; WORK="$2"
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
command -v node >/dev/null || { echo "node not found: install the Debian packages nodejs and npm"; exit 1; }
command -v npm >/dev/null || { echo "npm not found: install the Debian package npm"; exit 1; }
mkdir -p "$WORK"
# Modules resolve next to the script, so the check runs from the work dir.
cp "$HERE/package.json" "$HERE/package-lock.json" "$HERE/check_mcap.mjs" "$HERE/check_sim_mcap.mjs" "$WORK/"
if ! cmp -s "$HERE/package-lock.json" "$WORK/node_modules/.talus-lock" 2>/dev/null; then
  (cd "$WORK" && npm ci --no-audit --no-fund --loglevel=error)
  cp "$HERE/package-lock.json" "$WORK/node_modules/.talus-lock"
fi

export TALUS_DOMAIN_ID="${TALUS_DOMAIN_ID:-$(( 100 + (RANDOM + $$) % 130 ))}"
export TALUS_CONFIG_DIR="${TALUS_CONFIG_DIR:-$HERE/../../../config}"
FILE="$WORK/live.mcap"
rm -f "$FILE" "$WORK"/live-*.mcap
"$BIN/talus-record" --output "$FILE" --subject S-js --weight 71.5 --law pid --gain kp=1200 --gain kd=35 \
  --duration 7 > "$WORK/record.log" 2>&1 &
REC=$!
trap 'kill $REC 2>/dev/null || true' EXIT
sleep 1.5
"$BIN/talus-contract-probe" publish --seconds 3 > "$WORK/probe.log" 2>&1
wait $REC || { echo "talus-record failed:"; cat "$WORK/record.log"; exit 1; }
trap - EXIT
cat "$WORK/record.log"
ROUNDS=$(sed -n 's/.*published \([0-9]*\) rounds.*/\1/p' "$WORK/probe.log")
"$BIN/talus-record-expected" --count "$ROUNDS" > "$WORK/expected.json"

cd "$WORK"
node check_mcap.mjs --file "$FILE" --expected expected.json --subject S-js --min-per-topic 20
for c in lz4 none; do
  "$BIN/talus-mcap" recover "$FILE" "live-$c.mcap" --compression "$c" > /dev/null
  node check_mcap.mjs --file "live-$c.mcap" --expected expected.json --subject S-js --min-per-topic 20
done

rm -f "$WORK/sim.mcap" "$WORK/sim.csv"
"$BIN/talus-sim" --rig --ticks 1500 --mcap "$WORK/sim.mcap" --out "$WORK/sim.csv" --quiet
node check_sim_mcap.mjs --file "$WORK/sim.mcap" --csv "$WORK/sim.csv" --ticks 1500
