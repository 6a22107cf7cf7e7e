#!/usr/bin/env bash
# ctest: bounded libFuzzer run of talus_trialfile's reader, IDL parser and CDR decoder.
#   run_fuzz.sh <talus_mcap_fuzz> <talus-mcap-seeds> <work dir> <seconds>
set -euo pipefail
FUZZER="$1"; SEEDS="$2"; WORK="$3"; SECONDS_MAX="$4"
mkdir -p "$WORK/corpus" "$WORK/artifacts"
"$SEEDS" "$WORK/corpus"
cd "$WORK"
"$FUZZER" -max_total_time="$SECONDS_MAX" -rss_limit_mb=1024 -timeout=10 -max_len=65536 \
  -artifact_prefix="$WORK/artifacts/" -print_final_stats=1 corpus 2>&1 | tail -25
