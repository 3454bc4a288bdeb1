#!/usr/bin/env bash
# Firmware-in-the-loop smoke run (extras/firmware): sketches built for the Uno and the Mega with the
# real Arduino core run on simulated ATmegas (libsimavr). HelloEncoderless prints the library
# version; HarnessProbe (extras/firmware/sketches) checks every wire of the harness on its test
# board: TWI (WHO_AM_I with a repeated start, a register write, NACK from an empty address), ADC
# counts read back exactly, a driven button input, the harness's pulse measurement against
# cycle-counted pulses, the Servo library's pulses against the commanded widths, servo stop after
# detach, and EEPROM persisted across two runs; then the probe on the virtual robot. One RESULT line
# per check.
set -uo pipefail
ROOT="${EL_ROOT:?run through test/run}"
export EL_FIRMWARE_BUILD="$EL_BUILD/firmware"
B="$EL_FIRMWARE_BUILD/smoke"
rm -rf "$B"
mkdir -p "$B"
RUN="$ROOT/extras/firmware/run"
# The simulator library that stage 10 just built from this tree, if it is newer than its sources.
sim_lib="$EL_BUILD/native/sim/libencoderless_sim.a"
newer="$( { find "$ROOT/extras/sim" -maxdepth 1 -newer "$sim_lib"; find "$ROOT/extras/sim/models" "$ROOT/extras/sim/fidelity" \
  "$ROOT/src" "$ROOT/test/fakes" -newer "$sim_lib"; } 2>/dev/null | head -1)"
if [ -f "$sim_lib" ] && [ -z "$newer" ]; then
  export EL_SIM_PREBUILT="$sim_lib"
fi

pass() { echo "RESULT PASS $1"; }
fail() { echo "RESULT FAIL $1: $2"; }
# stat FILE KEY -> value of KEY= in a --stats file
stat() { sed -n "s/^$2=//p" "$1" | head -1; }
# near VALUE TARGET TOL -> exit 0 if |VALUE - TARGET| <= TOL
near() { awk -v v="$1" -v t="$2" -v e="$3" 'BEGIN { d = v - t; if (d < 0) d = -d; exit !(v != "" && d <= e) }'; }
# modal pulse width of a "widths=" histogram ("1299:5 1300:39 ...")
mode_width() { echo "$1" | tr ' ' '\n' | awk -F: '$2 > n { n = $2; w = $1 } END { print w }'; }

# --- the harness builds -------------------------------------------------------------------------
if "$RUN" --help-harness >"$B/harness-help.txt" 2>&1; then
  pass firmware:harness-build
else
  tail -20 "$B/harness-help.txt"
  fail firmware:harness-build "see $EL_FIRMWARE_BUILD/harness/build.log"
  exit 0
fi

version="$(sed -n 's/^version=//p' "$ROOT/library.properties")"
for board in mega uno; do
  # --- HelloEncoderless prints the version ------------------------------------------------------
  out="$B/hello-$board"
  "$RUN" HelloEncoderless --board "$board" --test-board --seconds 3 --until "Encoderless" \
    --stats "$out.stats" >"$out.uart" 2>"$out.err"
  rc=$?
  if [ $rc -eq 0 ] && grep -qx "Encoderless $version" "$out.uart"; then
    pass "firmware:hello@$board"
  else
    sed 's/^/    /' "$out.err" | tail -8
    fail "firmware:hello@$board" "exit $rc, expected the line 'Encoderless $version', got '$(head -1 "$out.uart")'"
  fi
  mhz="$(stat "$out.stats" simulated_mhz)"

  # --- HarnessProbe on the test board, twice with one EEPROM file ------------------------------
  ee="$B/probe-$board.eeprom"
  rm -f "$ee"
  for n in 1 2; do
    out="$B/probe-$board-$n"
    "$RUN" HarnessProbe --board "$board" --test-board --quiet-build --seconds 3 --until "probe done" \
      --adc-start 5 --adc-step 97 --input-pins 2 --input-low-until 0.5 --eeprom "$ee" \
      --stats "$out.stats" --pulses-csv "$out.pulses.csv" >"$out.uart" 2>"$out.err"
    echo $? >"$out.rc"
  done
  out="$B/probe-$board-1"
  u="$out.uart" s="$out.stats"
  rc="$(cat "$out.rc")"
  if [ "$rc" != 0 ]; then
    sed 's/^/    /' "$out.err" | tail -8
    fail "firmware:probe-run@$board" "exit $rc (2 = crashed, 3 = never printed 'probe done')"
    continue
  fi
  pass "firmware:probe-run@$board"

  # TWI: WHO_AM_I through a repeated start, the wake write reached the device, empty address NACKs.
  if grep -qx "whoami=0x68" "$u" && grep -qx "wake_err=0" "$u" && grep -qx "pwr=0x00" "$u" \
     && [ "$(stat "$s" test_mpu_pwr_mgmt_1)" = 0 ] && ! grep -qx "empty_err=0" "$u" \
     && [ "$(stat "$s" twi_nacks)" = 1 ]; then
    pass "firmware:twi@$board"
  else
    fail "firmware:twi@$board" "$(grep -E 'whoami|wake_err|pwr|empty_err' "$u" | tr '\n' ' ')device PWR_MGMT_1=$(stat "$s" test_mpu_pwr_mgmt_1) nacks=$(stat "$s" twi_nacks)"
  fi

  # ADC: the board answered 5, 102, 199, ... (step 97); the sketch must read exactly those counts.
  want="$(awk 'BEGIN { for (k = 0; k < 9; ++k) printf "%s%d", (k ? "," : ""), (5 + 97 * k) % 1024 }')"
  got="$(sed -n 's/^adc=//p' "$u"),$(sed -n 's/^adc_later=//p' "$u")"
  if [ "$got" = "$want" ] && [ "$(stat "$s" adc_conversions)" = 9 ]; then
    pass "firmware:adc@$board"
  else
    fail "firmware:adc@$board" "read '$got', board answered '$want' ($(stat "$s" adc_conversions) conversions)"
  fi

  # Button on pin 2: held low for the first 0.5 s, then released (pull-up reads 1).
  if grep -qx "button=0" "$u" && grep -qx "button_later=1" "$u"; then
    pass "firmware:button@$board"
  else
    fail "firmware:button@$board" "$(grep button "$u" | tr '\n' ' ')(expected button=0 then button_later=1)"
  fi

  # Pulse measurement: five pulses of 1234 us + the 5 cycles of the port write, interrupts off.
  exact="$(awk -F, 'NR > 1 && $2 == 7 && $3 > 1200 && $3 < 1270 { n++; s += $3; if ($3 < lo || !lo) lo = $3; if ($3 > hi) hi = $3 }
                    END { printf "%d %.4f %.4f %.4f", n, (n ? s / n : 0), lo, hi }' "$out.pulses.csv")"
  read -r n mean lo hi <<<"$exact"
  if [ "$n" = 5 ] && near "$lo" 1234.3125 0.1 && near "$hi" 1234.3125 0.1; then
    pass "firmware:pulse-measure@$board"
  else
    fail "firmware:pulse-measure@$board" "$n pulses near 1234 us, $lo..$hi us (expected 5 of 1234.31 us)"
  fi

  # The Servo library's pulses: commanded 1300 us on pin 7 and 1700 us on pin 6, 20 ms frames.
  ok=1 why=""
  for pw in 7:1300 6:1700; do
    pin="${pw%%:*}" cmd="${pw##*:}"
    m="$(mode_width "$(stat "$s" "servo${pin}_widths")")"
    period="$(stat "$s" "servo${pin}_period_us")"
    stops="$(stat "$s" "servo${pin}_stops")"
    if ! near "$m" "$cmd" 2 || ! near "$period" 20000 10 || [ "$stops" != 1 ]; then
      ok=0 why="$why pin $pin: modal width $m us (commanded $cmd), period $period us, stops $stops;"
    fi
  done
  if [ $ok -eq 1 ]; then pass "firmware:servo-pulses@$board"; else fail "firmware:servo-pulses@$board" "$why"; fi

  # EEPROM: the boot counter in byte 0 survives into the second run through the --eeprom file.
  b1="$(sed -n 's/^boots=//p' "$u")" b2="$(sed -n 's/^boots=//p' "$B/probe-$board-2.uart")"
  if [ "$b1" = 1 ] && [ "$b2" = 2 ] && [ "$(cat "$B/probe-$board-2.rc")" = 0 ]; then
    pass "firmware:eeprom-persist@$board"
  else
    fail "firmware:eeprom-persist@$board" "boots printed '$b1' then '$b2' (expected 1 then 2)"
  fi
  # The same sketch on the virtual robot (extras/sim, default gnbot) 30 cm from a wall: WHO_AM_I from
  # the MPU6050 register model, the IR ranger on A0, the measured pulses driving the servo models.
  out="$B/probe-$board-robot"
  "$RUN" HarnessProbe --board "$board" --quiet-build --seconds 3 --until "probe done" \
    --wall 30,-50,30,50 --stats "$out.stats" >"$out.uart" 2>"$out.err"
  rc=$?
  x="$(stat "$out.stats" truth_x_cm)" adc="$(sed -n 's/^adc_later=//p' "$out.uart")"
  if [ $rc -eq 0 ] && grep -qx "whoami=0x68" "$out.uart" && awk -v x="$x" -v a="$adc" 'BEGIN { exit !(x > 3 && x < 30 && a > 100 && a < 900) }'; then
    pass "firmware:robot@$board"
  else
    sed 's/^/    /' "$out.err" | tail -5
    fail "firmware:robot@$board" "exit $rc, $(grep whoami "$out.uart"), robot moved to x=$x cm (expected 3..30), IR read '$adc' (expected 100..900)"
  fi
  echo "    $board: $mhz simulated MHz (HelloEncoderless); on the robot: x $x cm after 1.1 s, IR $adc counts"

  # Drive examples on the robot with nothing stored (the defaults path): they must not crash, and
  # their stack must stay clear of the static data (the harness paints the RAM above it and finds
  # the deepest byte written, interrupts included) with 64 bytes to spare for paths a few seconds
  # do not take. An Uno's DriveSquare once ran 1 byte short and crashed at start-up.
  sketches="DriveSquare"
  [ "$board" = uno ] && sketches="DriveSquare WallBounce"
  for sk in $sketches; do
    out="$B/$sk-$board"
    rm -f "$out.eeprom"
    "$RUN" "$sk" --board "$board" --quiet-build --seconds 6 --eeprom "$out.eeprom" --stats "$out.stats" \
      >"$out.uart" 2>"$out.err"
    rc=$?
    peak="$(stat "$out.stats" stack_peak_bytes)" room="$(stat "$out.stats" stack_room_bytes)"
    if [ $rc -eq 0 ] && [ -n "$peak" ] && [ -n "$room" ] && [ "$room" -gt 0 ] && [ $((peak + 64)) -le "$room" ]; then
      pass "firmware:stack-$sk@$board"
    else
      sed 's/^/    /' "$out.err" | tail -4
      fail "firmware:stack-$sk@$board" "exit $rc (2 = crashed), stack peak '$peak' of '$room' bytes (needs 64 to spare)"
    fi
    echo "    $board $sk: stack peak $peak of $room bytes"
  done
done
exit 0
