#!/usr/bin/env bash
# ctest_digest_test.sh <ctest-digest.sh>: the digest names a test that failed twice as failed, one
# that failed then passed its retry as flaky (with its gtest failure lines), and says nothing of
# a test that passed; with no failure it says every test passed.
set -euo pipefail
DIGEST="$1"
W="$(mktemp -d)"
trap 'rm -rf "$W"' EXIT
T="$W/Testing/Temporary"
mkdir -p "$T"
entry() {  # entry <name> <Passed|Failed> <output lines...>
  local name="$1" result="$2"; shift 2
  printf '1/3 Testing: %s\n1/3 Test: %s\nCommand: "x"\nOutput:\n----------------------------------------------------------\n' "$name" "$name"
  printf '%s\n' "$@"
  printf '<end of output>\nTest time =   0.01 sec\n----------------------------------------------------------\nTest %s.\n\n' "$result"
}
fail() { echo "ctest_digest_test: $*"; echo "--- digest:"; echo "$out"; exit 1; }

{ entry Good.Test Passed "[  PASSED  ] 1 test."
  entry Flaky.Test Failed "[ RUN      ] Flaky.Test" "/src/a_test.cpp:12: Failure" "Value of: driving()" \
    "  Actual: false" "[  FAILED  ] Flaky.Test (15 ms)" "[  PASSED  ] 0 tests."
  entry Hard.Test Failed "always bad"; } > "$T/LastTest.first.log"
{ entry Flaky.Test Passed "[  PASSED  ] 1 test."
  entry Hard.Test Failed "always bad"; } > "$T/LastTest.log"
out="$(bash "$DIGEST" "$W")"
grep -q "1 failed, 1 flaky" <<<"$out" || fail "counts"
grep -q "flaky  Flaky.Test" <<<"$out" || fail "the flaky test is not named"
grep -q "a_test.cpp:12: Failure" <<<"$out" || fail "the flaky test's failure line is missing"
grep -q "Actual: false" <<<"$out" || fail "the lines after the failure are missing"
grep -q "PASSED  \] 0 tests" <<<"$out" && fail "lines after the test's [  FAILED  ] line were kept"
grep -q "FAILED Hard.Test (2 of 2 runs failed)" <<<"$out" || fail "the failed test is not named"
grep -q "always bad" <<<"$out" || fail "a failure without gtest lines shows no output"
grep -q "Good.Test" <<<"$out" && fail "a passing test is named"

rm "$T/LastTest.first.log"
entry Good.Test Passed "ok" > "$T/LastTest.log"
out="$(bash "$DIGEST" "$W")"
grep -q "every test passed on its first run" <<<"$out" || fail "all passed"
echo "ok"
