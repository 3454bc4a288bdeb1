#!/usr/bin/env bash
# Native build (CMake) and every CTest test: unit suites in C++11 and C++17, simulator tests,
# behaviour tests in the virtual robot. One RESULT line per CTest test.
set -uo pipefail
B="$EL_BUILD/native"
if ! cmake -S "$EL_ROOT/test" -B "$B" -DCMAKE_BUILD_TYPE=RelWithDebInfo >"$B.configure.log" 2>&1; then
  tail -30 "$B.configure.log"; echo "RESULT FAIL native-configure: see $B.configure.log"; exit 0
fi
if ! cmake --build "$B" -j "$EL_JOBS" >"$B.build.log" 2>&1; then
  grep -E 'error|Error' "$B.build.log" | head -40
  echo "RESULT FAIL native-build: see $B.build.log"; exit 0
fi
echo "RESULT PASS native-build"
( cd "$B" && ctest -j "$EL_JOBS" --output-on-failure --timeout 300 ) >"$B.ctest.log" 2>&1
grep -E '^ *[0-9]+/[0-9]+ Test +#' "$B.ctest.log" | while read -r line; do
  tname=$(echo "$line" | sed -E 's/.*Test +#[0-9]+: ([^ ]+) .*/\1/')
  if echo "$line" | grep -q ' Passed '; then echo "RESULT PASS ctest:$tname"; else echo "RESULT FAIL ctest:$tname: $(echo "$line" | sed -E 's/.*\*\*\*//; s/ +[0-9.]+ sec//')"; fi
done
grep -E 'tests passed|tests failed' "$B.ctest.log"
if grep -q 'tests failed' "$B.ctest.log" && ! grep -q ' 0 tests failed' "$B.ctest.log"; then
  sed -n '/The following tests FAILED/,$p' "$B.ctest.log"
  grep -B2 -A12 'ERROR:' "$B.ctest.log" | head -80
fi
