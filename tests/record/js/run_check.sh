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
  (cd "$WORK" && timeout 300 npm ci --no-audit --no-fund --loglevel=error) || { echo "npm ci failed or timed out ($?)"; exit 1; }
  cp "$HERE/package-lock.json" "$WORK/node_modules/.talus-lock"
fi

# A domain of its own, claimed as tests/support's unique_domain_id() does (an exclusive lock on
# /tmp/talus-domain-<id>.lock held for the script's lifetime), so no parallel test shares it.
if [ -z "${TALUS_DOMAIN_ID:-}" ]; then
  start=$(( (RANDOM + $$) % 130 ))
  for i in $(seq 0 129); do
    id=$(( 100 + (start + i) % 130 ))
    exec {lockfd}>"/tmp/talus-domain-$id.lock"
    if flock -n "$lockfd"; then TALUS_DOMAIN_ID=$id; break; fi
    exec {lockfd}>&-
  done
  export TALUS_DOMAIN_ID="${TALUS_DOMAIN_ID:-$(( 100 + start ))}"
fi
# Every step bounded, so a hang names itself instead of running into ctest's timeout.
step() { local limit="$1"; shift; echo "-- $*" | cut -c1-160; timeout --kill-after=5 "$limit" "$@" || { rc=$?; echo "FAILED (exit $rc; 124 = timed out after $limit s): $*"; exit 1; }; }
export TALUS_CONFIG_DIR="${TALUS_CONFIG_DIR:-$HERE/../../../config}"
FILE="$WORK/live.mcap"
rm -f "$FILE" "$WORK"/live-*.mcap
# The recorder runs until the probe is done (SIGTERM then, as talus-launch stops it), not for a fixed
# duration: on a loaded host its start-up alone can take seconds.
timeout --kill-after=5 120 "$BIN/talus-record" --output "$FILE" --subject S-js --weight 71.5 --law pid --gain kp=1200 --gain kd=35 \
  > "$WORK/record.log" 2>&1 &
REC=$!
trap 'kill $REC 2>/dev/null || true' EXIT
for _ in $(seq 1 300); do
  grep -q "recording to " "$WORK/record.log" 2>/dev/null && break
  kill -0 $REC 2>/dev/null || break
  sleep 0.1
done
grep -q "recording to " "$WORK/record.log" || { echo "talus-record did not start recording within 30 s:"; cat "$WORK/record.log"; exit 1; }
sleep 1 # discovery: the probe's writers match the recorder's readers
timeout --kill-after=5 60 "$BIN/talus-contract-probe" publish --seconds 3 > "$WORK/probe.log" 2>&1 ||
  { echo "talus-contract-probe failed ($?):"; cat "$WORK/probe.log"; exit 1; }
sleep 1 # the last rounds reach the recorder
# To the recorder itself: GNU timeout would pass a signal on twice (to its child and to its
# process group), and a second signal makes talus-record exit at once (130), unfinished.
pkill -TERM -P $REC
rc=0; wait $REC || rc=$?
if [ "$rc" = 124 ] && grep -q "talus-record\] \[info\] recorded " "$WORK/record.log"; then
  # The file was finished and closed (its last log line), but the process had not exited by the
  # time limit (seen twice in fresh-clone runs: a hang in DDS teardown). The readers below still
  # judge the file; the hang is reported, not hidden.
  echo "WARNING: talus-record finished its file but did not exit; killed by timeout (teardown hang)"
elif [ "$rc" != 0 ]; then
  echo "talus-record failed ($rc):"; cat "$WORK/record.log"; exit 1
fi
trap - EXIT
cat "$WORK/record.log"
ROUNDS=$(sed -n 's/.*published \([0-9]*\) rounds.*/\1/p' "$WORK/probe.log")
timeout 60 "$BIN/talus-record-expected" --count "$ROUNDS" > "$WORK/expected.json"

cd "$WORK"
step 60 node check_mcap.mjs --file "$FILE" --expected expected.json --subject S-js --min-per-topic 20
for c in lz4 none; do
  step 60 "$BIN/talus-mcap" recover "$FILE" "live-$c.mcap" --compression "$c" > /dev/null
  step 60 node check_mcap.mjs --file "live-$c.mcap" --expected expected.json --subject S-js --min-per-topic 20
done

rm -f "$WORK/sim.mcap" "$WORK/sim.csv"
step 120 "$BIN/talus-sim" --rig --ticks 1500 --mcap "$WORK/sim.mcap" --out "$WORK/sim.csv" --quiet
step 60 node check_sim_mcap.mjs --file "$WORK/sim.mcap" --csv "$WORK/sim.csv" --ticks 1500
