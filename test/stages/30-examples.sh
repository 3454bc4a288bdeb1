#!/usr/bin/env bash
# Every examples/<Name>/<Name>.ino built with arduino-builder against Debian's Arduino AVR core for
# the Uno and the Mega 2560 (extras/tools/build-example: this repository as the Encoderless library,
# the project's own Servo library, all warnings on; a warning in one of our files fails the build).
# One RESULT line per example and board, then a table of flash and static RAM, also written to
# $EL_BUILD/sizes.csv (example,board,flash_bytes,ram_bytes).
set -uo pipefail
ROOT="${EL_ROOT:?run through test/run}"
B="$EL_BUILD/examples"
JOBS="${EL_JOBS:-2}"
rm -rf "$B"
mkdir -p "$B"
# The compiled core is cached per board across runs (it does not depend on the library).
export EL_ARDUINO_CACHE="$EL_BUILD/arduino-core-cache"
BOARDS="uno mega"

examples=()
for d in "$ROOT"/examples/*/; do
  [ -d "$d" ] || continue
  name="$(basename "$d")"
  if [ -f "$d/$name.ino" ]; then
    examples+=("$name")
  else
    echo "RESULT FAIL example:$name: examples/$name/ has no $name.ino"
  fi
done
if [ ${#examples[@]} -eq 0 ]; then
  echo "RESULT FAIL examples: no examples/<Name>/<Name>.ino found"
  exit 0
fi

# One build: writes <name>@<board>.{out,err,rc} next to its own build folder.
build_one() {
  local name="$1" board="$2" dir="$B/$1@$2"
  "$ROOT/extras/tools/build-example" "$ROOT/examples/$name" "$board" "$dir" >"$dir.out" 2>"$dir.err"
  echo $? >"$dir.rc"
}
export -f build_one
export ROOT B

# An example may name the boards it supports in a line "// boards: mega" of its .ino; on the other
# boards it must refuse with an #error that says why (checked below), not overflow or miscompile.
boards_of() {
  local b
  b="$(sed -n 's|^// boards: *||p' "$ROOT/examples/$1/$1.ino" | head -1)"
  echo "${b:-$BOARDS}"
}

# The first example for each board goes first (the two boards in parallel), so that the core cache
# of a board is filled by one build before others read it.
for board in $BOARDS; do echo "${examples[0]} $board"; done | xargs -P "$JOBS" -n 2 bash -c 'build_one "$@"' _
for name in "${examples[@]:1}"; do
  for board in $BOARDS; do echo "$name $board"; done
done | xargs -r -P "$JOBS" -n 2 bash -c 'build_one "$@"' _

# Our Servo library on its own with -Werror (examples reach it only when they include Servo.h).
ARD=/usr/share/arduino/hardware/arduino/avr
for target in "uno atmega328p standard ARDUINO_AVR_UNO" "mega atmega2560 mega ARDUINO_AVR_MEGA2560"; do
  set -- $target
  if avr-g++ -std=gnu++11 -Os -mmcu="$2" -Wall -Wextra -Werror -DF_CPU=16000000L -DARDUINO=10819 \
    -DARDUINO_ARCH_AVR -D"$4" -DDECIMAL_DIG=__DECIMAL_DIG__ -I"$ARD/cores/arduino" -I"$ARD/variants/$3" \
    -c "$ROOT/extras/libraries/Servo/src/Servo.cpp" -o "$B/servo-$1.o" >"$B/servo-$1.log" 2>&1; then
    echo "RESULT PASS servo-library@$1"
  else
    sed "s|$ROOT/||g" "$B/servo-$1.log" | grep -E 'error|warning' | head -8 | sed 's/^/    /'
    echo "RESULT FAIL servo-library@$1: extras/libraries/Servo/src/Servo.cpp does not compile with -Werror"
  fi
done

csv="$EL_BUILD/sizes.csv"
echo "example,board,flash_bytes,ram_bytes" >"$csv"
table=""
for name in "${examples[@]}"; do
  for board in $BOARDS; do
    base="$B/$name@$board"
    rc="$(cat "$base.rc" 2>/dev/null || echo 1)"
    flash="$(sed -n 's/^flash_bytes=//p' "$base.out" 2>/dev/null)"
    ram="$(sed -n 's/^ram_bytes=//p' "$base.out" 2>/dev/null)"
    if ! echo " $(boards_of "$name") " | grep -q " $board "; then
      why="$(grep -ohE '#error[^"]*"[^"]*"|error: #error [^\n]*' "$base/build.log" 2>/dev/null | head -1)"
      if [ "$rc" != 0 ] && [ -n "$why" ]; then
        echo "RESULT PASS example:$name@$board refuses with a clear error: ${why#*#error }"
      else
        echo "RESULT FAIL example:$name@$board: not a supported board, but it did not stop with an #error saying so"
      fi
      continue
    fi
    case "$rc" in
      0) echo "RESULT PASS example:$name@$board" ;;
      2) sed 's/^/    /' "$base.err"
         echo "RESULT FAIL example:$name@$board: compiler warnings in examples/$name or src/ (see above)" ;;
      *) sed 's/^/    /' "$base.err"
         echo "RESULT FAIL example:$name@$board: build failed (log: $base/build.log)" ;;
    esac
    if [ -n "$flash" ] && [ -n "$ram" ]; then
      echo "$name,$board,$flash,$ram" >>"$csv"
      case "$board" in
        uno) fmax=32256; rmax=2048 ;;
        mega) fmax=253952; rmax=8192 ;;
      esac
      table+="$(printf '  %-28s %-5s %8d %6.1f%% %8d %6.1f%%' "$name" "$board" "$flash" \
        "$(echo "$flash $fmax" | awk '{print 100*$1/$2}')" "$ram" "$(echo "$ram $rmax" | awk '{print 100*$1/$2}')")"$'\n'
    fi
  done
done
echo "  sizes (flash = program memory, RAM = static data; also in $csv):"
printf '  %-28s %-5s %8s %7s %8s %7s\n' example board flash_B "of max" ram_B "of max"
printf '%s' "$table"
