#!/usr/bin/env bash
# Simulator fidelity: the virtual GNBot's experiments against the real measurements in
# extras/data/gnbot (extras/sim/fidelity/run does the same by hand). One RESULT line per counted
# fidelity row, then the summary; plots in $EL_BUILD/fidelity. Also prints the simulator's speed
# (information only; timing is never asserted).
set -uo pipefail
F="$EL_BUILD/native/sim/bin/fidelity"
S="$EL_BUILD/native/sim/bin/sim_bench"
if [ ! -x "$F" ]; then  # stage 10 did not build it: build the simulator on its own
  B="$EL_BUILD/sim"
  mkdir -p "$B"
  if ! { cmake -S "$EL_ROOT/extras/sim" -B "$B" -DCMAKE_BUILD_TYPE=Release >"$B/configure.log" 2>&1 &&
         cmake --build "$B" -j "${EL_JOBS:-2}" --target fidelity sim_bench >"$B/build.log" 2>&1; }; then
    grep -E 'error|Error' "$B/build.log" "$B/configure.log" | head -20
    echo "RESULT FAIL fidelity-build: see $B/build.log"
    exit 0
  fi
  F="$B/bin/fidelity"
  S="$B/bin/sim_bench"
fi
log="$EL_BUILD/fidelity.log"
"$F" --results --out "$EL_BUILD/fidelity" >"$log" 2>&1
rc=$?
grep '^RESULT' "$log"
summary=$(grep '^fidelity:' "$log" | tail -1)
if [ -z "$summary" ]; then
  tail -20 "$log"
  echo "RESULT FAIL fidelity-summary: no summary line (exit $rc), see $log"
elif [ "$rc" -eq 0 ]; then
  echo "RESULT PASS fidelity-summary: ${summary#fidelity: }"
else
  echo "RESULT FAIL fidelity-summary: ${summary#fidelity: } (table in $log)"
fi
[ -x "$S" ] && "$S" --seconds 120 | grep '^sim_bench:' | tail -1
exit 0
