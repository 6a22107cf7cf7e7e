#!/usr/bin/env bash
# ctest-digest.sh <build dir>: what the last ctest run failed, short enough to be read at the end
# of a long log (CI shows the head and the tail of it).
#   - a test that failed and then passed on its retry is named as flaky, with the first run's
#     failure lines: it is reported, not hidden;
#   - a test whose last run failed is named with the failure lines of that run (gtest's
#     "file:line: Failure" blocks, else the last lines of its output).
# Reads Testing/Temporary/LastTest.first.log (the whole run, kept by ./talus test before its
# retry) and LastTest.log (the retry's, or the whole run's when nothing was retried).
set -euo pipefail
DIR="${1:?usage: ctest-digest.sh <build dir>}/Testing/Temporary"
[ -f "$DIR/LastTest.log" ] || { echo "ctest-digest: no $DIR/LastTest.log"; exit 0; }
LOGS=()
[ -f "$DIR/LastTest.first.log" ] && LOGS+=("$DIR/LastTest.first.log")
LOGS+=("$DIR/LastTest.log")
awk -v dir="$DIR" '
  function keep(line) { if (nkey < 14) key[++nkey] = substr(line, 1, 220) }
  function summary(   i, s) {
    s = ""
    if (nkey == 0) { start = nout > 10 ? nout - 9 : 1; for (i = start; i <= nout; i++) s = s "    | " out[i] "\n" }
    else for (i = 1; i <= nkey; i++) s = s "    | " key[i] "\n"
    return s
  }
  /^[0-9]+\/[0-9]+ Testing: / { name = $0; sub(/^[0-9]+\/[0-9]+ Testing: /, "", name); inout = 0; next }
  /^Output:$/ { inout = 1; nout = 0; nkey = 0; after = 0; getline; next }
  inout && /^<end of output>$/ { inout = 0; next }
  inout {
    out[++nout] = substr($0, 1, 220)
    if ($0 ~ /^\[  FAILED  \] .*\(/) { keep($0); after = 0; next }  # the end line of the test
    if ($0 ~ /: Failure$/ || $0 ~ /^FAILED/) { keep($0); after = 5; next }
    if (after > 0) { keep($0); after-- }
    next
  }
  /^Test (Failed|Timeout|Not Run|Exception)/ {
    runs[name]++; failed[name]++; last[name] = "failed"; detail[name] = summary(); next
  }
  /^Test Passed\./ { runs[name]++; if (name in failed) last[name] = "passed"; next }
  END {
    nflaky = 0; nfail = 0
    for (t in failed) { if (last[t] == "passed") nflaky++; else nfail++ }
    if (nflaky + nfail == 0) { print "ctest digest: every test passed on its first run"; exit }
    printf "ctest digest: %d failed, %d flaky (failed, then passed on the retry) - %s\n", nfail, nflaky, dir
    for (t in failed) if (last[t] == "passed") printf "  flaky  %s; its failed run:\n%s", t, detail[t]
    for (t in failed) if (last[t] != "passed") printf "  FAILED %s (%d of %d runs failed); the last:\n%s", t, failed[t], runs[t], detail[t]
  }
' "${LOGS[@]}"
