#!/usr/bin/env bash
# The main job, shortened, with loose bounds (the full run and its targets: extras/sim/run): the
# IR fit with a scripted operator, SelfCalibrate calibrating the virtual GNBot, the evaluation with
# a shorter drift line and wall-bounce, then a small randomised population. Bounds are the thesis's
# own figures with a 1.5x margin: a single seed's result scatters (each speed point and the gyro
# scale come from one IR run each), and the targets themselves are printed by extras/sim/run.
set -uo pipefail
B="$EL_BUILD/native/mainjob"
O="$EL_BUILD/mainjob"
mkdir -p "$O"
for p in main_job irfit_job openloop_job; do
  [ -x "$B/$p" ] || { echo "RESULT FAIL mainjob-build: $B/$p missing (see the native build)"; exit 0; }
done
R="$EL_ROOT/extras/sim/robots/gnbot.robot"
rm -f "$O/eeprom.bin"
if "$B/irfit_job" --robot "$R" --seed 2 --eeprom "$O/eeprom.bin" --out "$O" >"$O/irfit.log" 2>&1; then
  echo "RESULT PASS mainjob:ir-fit"
else
  echo "RESULT FAIL mainjob:ir-fit: $(tail -2 "$O/irfit.log" | tr '\n' ' ')"
fi
"$B/openloop_job" --robot "$R" --seed 2 --out "$O" --wall-bounce-s 60 >"$O/openloop.log" 2>&1 \
  && echo "RESULT PASS mainjob:open-loop" || echo "RESULT FAIL mainjob:open-loop: see $O/openloop.log"
"$B/main_job" --robot "$R" --seed 2 --out "$O" --eeprom "$O/eeprom.bin" --drift-cycles 6 --wall-bounce-s 60 \
  >"$O/main_job.log" 2>&1
S="$O/summary.csv"
[ -f "$S" ] || { echo "RESULT FAIL mainjob:summary: no $S ($(tail -3 "$O/main_job.log" | tr '\n' ' '))"; exit 0; }
cat "$O/main_job.log" | sed -n '/^metric/,$p'
check() {  # metric, bound, direction (le|ge)
  local v
  v=$(awk -F, -v m="$1" '$1 == m { print $2 }' "$S")
  if [ -z "$v" ]; then echo "RESULT FAIL mainjob:$1: missing in summary.csv"; return; fi
  if awk -v v="$v" -v b="$2" -v d="$3" 'BEGIN { exit !((d == "le" && v <= b) || (d == "ge" && v >= b)) }'; then
    echo "RESULT PASS mainjob:$1 ($v, bound $2)"
  else
    echo "RESULT FAIL mainjob:$1: $v, bound $3 $2"
  fi
}
check calibration_ok 1 ge
check calibration_time_s 60 le
check square_drift_cm_per_m 4.5 le
check circle_error_cm_per_m 12 le
check line_drift_cm_per_m_2_6 9 le
check line_drift_cm_per_m_6_10 13.5 le
check yaw_drift_deg_per_min 3 le
check wallbounce_leg_bend_cm_per_m 2 le
for f in squares.svg circles.svg wallbounce.svg path_square_40.csv; do
  [ -s "$O/$f" ] && echo "RESULT PASS mainjob:file:$f" || echo "RESULT FAIL mainjob:file:$f missing"
done
# extras/sim/run --seeds: medians over runs (odd and even counts, a metric one run lacks) and the
# table of a summary file
M="$O/medians"
mkdir -p "$M"
printf 'metric,value\nx,1\ny,5\n' >"$M/a.csv"
printf 'metric,value\nx,3\ny,7\n' >"$M/b.csv"
printf 'metric,value\nx,2\ncalibration_time_s,41.5\n' >"$M/c.csv"
"$EL_ROOT/extras/sim/mainjob/median-summaries" "$M" "$M/a.csv" "$M/b.csv" "$M/c.csv"
got="$(tr '\n' ' ' <"$M/summary.csv")" ranges="$(grep '^x,' "$M/seeds.csv")"
if [ "$got" = "metric,value calibration_time_s,41.5 x,2 y,6 " ] && [ "$ranges" = "x,2,1,3,3" ]; then
  echo "RESULT PASS mainjob:median-summaries"
else
  echo "RESULT FAIL mainjob:median-summaries: summary '$got', x row '$ranges' (expected x,2 y,6 and x,2,1,3,3)"
fi
if "$B/main_job" --table "$M/summary.csv" --out "$M" 2>&1 | grep -Eq '^self-calibration time \(s\) +41\.50 '; then
  echo "RESULT PASS mainjob:table-of-summary"
else
  echo "RESULT FAIL mainjob:table-of-summary: main_job --table did not print the calibration time 41.50"
fi
# a small population: every robot calibrates or fails with a reason, nothing hangs
if "$B/main_job" --robot "$R" --seed 5 --out "$O/population" --population 10 --jobs "$EL_JOBS" >"$O/population.log" 2>&1; then
  echo "RESULT PASS mainjob:population-10 ($(grep 'robots calibrated' "$O/population.log"))"
else
  echo "RESULT FAIL mainjob:population-10: $(grep -E 'calibrated|failed' "$O/population.log" | tr '\n' ' ')"
fi
