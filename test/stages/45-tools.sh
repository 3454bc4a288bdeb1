#!/usr/bin/env bash
# Host tools a user runs: extras/tools/fit-ir on every shared Sharp IR calibration table. The tool
# is built from scratch into this run's build dir (checks the "compiles on first use with g++"
# path), must end with "K=<V·cm> C=<V> max_error_10_40_cm=<cm>", and a per-sensor fit must keep
# the max error over 10-40 cm below 2 cm. Also: a bad file fails with a message, not a number.
set -uo pipefail
ROOT="${EL_ROOT:?run through test/run}"
export EL_TOOLS_BUILD="$EL_BUILD/tools"
rm -rf "$EL_TOOLS_BUILD"
mkdir -p "$EL_TOOLS_BUILD"

for f in ir_sensor_a ir_robot1 ir_robot2 ir_robot2_b; do
  csv="$ROOT/extras/data/gnbot/$f.csv"
  log="$EL_TOOLS_BUILD/fit-ir-$f.log"
  "$ROOT/extras/tools/fit-ir" "$csv" >"$log" 2>&1
  rc=$?
  if [ "$rc" -ne 0 ]; then
    tail -5 "$log"; echo "RESULT FAIL fit-ir:$f: exit status $rc (see $log)"; continue
  fi
  last=$(tail -1 "$log")
  if ! echo "$last" | grep -Eq '^K=[0-9]+\.[0-9]+ C=-?[0-9]+\.[0-9]+ max_error_10_40_cm=[0-9]+\.[0-9]+$'; then
    echo "RESULT FAIL fit-ir:$f: last line not 'K=.. C=.. max_error_10_40_cm=..': $last"; continue
  fi
  err=$(echo "$last" | sed -E 's/.*max_error_10_40_cm=//')
  if awk -v e="$err" 'BEGIN { exit !(e < 2.0) }'; then
    echo "RESULT PASS fit-ir:$f ($last)"
  else
    echo "RESULT FAIL fit-ir:$f: max error $err cm >= 2 cm ($last)"
  fi
done

bad="$EL_TOOLS_BUILD/bad.csv"
printf '# no distance column\nadc_min,adc_max\n300,310\n' >"$bad"
if out=$("$ROOT/extras/tools/fit-ir" "$bad" 2>&1); then
  echo "RESULT FAIL fit-ir:bad-file: accepted a table without distance_cm: $(echo "$out" | tail -1)"
elif echo "$out" | grep -q 'distance_cm'; then
  echo "RESULT PASS fit-ir:bad-file"
else
  echo "RESULT FAIL fit-ir:bad-file: no useful message: $out"
fi
