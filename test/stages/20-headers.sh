#!/usr/bin/env bash
# Every header under src/ compiled ALONE (and included twice, which checks its guard), so a header
# that includes <cmath> or forgets an include fails here and not on a user's board:
#   host-c++11, host-c++17   g++ -Wall -Wextra -Werror -fsyntax-only
#   avr                      avr-g++ -std=gnu++11 -Os -mmcu=atmega328p -Wall -Wextra -Werror
#   avr-arduino              the same with the Arduino core, Wire, EEPROM and our Servo on the path
#                            (headers in src/encoderless/arduino/ and src/Encoderless.h)
#   host-arduino             g++ -std=c++17 against the native Arduino runtime in extras/sim/arduino/
#                            (the same headers; skipped while that runtime does not exist)
# Then cheap rules over src/: no C++ standard library headers, no Arduino headers outside
# src/encoderless/arduino/ and src/Encoderless.h, no heap or exceptions.
# One RESULT line per header and target, and one per rule.
set -uo pipefail
ROOT="${EL_ROOT:?run through test/run}"
B="$EL_BUILD/headers"
JOBS="${EL_JOBS:-2}"
rm -rf "$B"
mkdir -p "$B"

ARD=/usr/share/arduino/hardware/arduino/avr
WARN="-Wall -Wextra -Werror"
export HOST_FLAGS="$WARN -I$ROOT/src -fsyntax-only"
export AVR_FLAGS="-std=gnu++11 -Os -mmcu=atmega328p $WARN -I$ROOT/src"
export AVR_ARDUINO_FLAGS="-I$ARD/cores/arduino -I$ARD/variants/standard -I$ARD/libraries/Wire/src \
-I$ARD/libraries/EEPROM/src -I$ROOT/extras/libraries/Servo/src -DARDUINO=10819 -DF_CPU=16000000L \
-DARDUINO_ARCH_AVR -DARDUINO_AVR_UNO -DDECIMAL_DIG=__DECIMAL_DIG__"
SIM_ARDUINO="$ROOT/extras/sim/arduino"
export HOST_ARDUINO_FLAGS="-std=c++17 -I$SIM_ARDUINO -I$ROOT/extras -I$ROOT/test -DARDUINO=10819"

# compile TARGET HEADER (relative to src/): writes $B/<id>.log and $B/<id>.rc
compile() {
  local target="$1" h="$2" id
  id="$target@$(echo "$h" | tr '/' '_')"
  local stub
  stub="$(printf '#include "%s"\n#include "%s"\n' "$h" "$h")"
  case "$target" in
    host-c++11) echo "$stub" | g++ -std=c++11 $HOST_FLAGS -x c++ - ;;
    host-c++17) echo "$stub" | g++ -std=c++17 $HOST_FLAGS -x c++ - ;;
    host-arduino) echo "$stub" | g++ $HOST_ARDUINO_FLAGS $HOST_FLAGS -x c++ - ;;
    avr) echo "$stub" | avr-g++ $AVR_FLAGS -x c++ -c - -o /dev/null ;;
    avr-arduino) echo "$stub" | avr-g++ $AVR_FLAGS $AVR_ARDUINO_FLAGS -x c++ -c - -o /dev/null ;;
  esac >"$B/$id.log" 2>&1
  echo $? >"$B/$id.rc"
}
export -f compile
export B

cd "$ROOT/src" || exit 1
headers="$(find . -name '*.h' | sed 's|^\./||' | LC_ALL=C sort)"
if [ -z "$headers" ]; then
  echo "RESULT FAIL headers: no headers under src/"
  exit 0
fi
have_sim_arduino=0
[ -d "$SIM_ARDUINO" ] && have_sim_arduino=1
[ "$have_sim_arduino" = 0 ] &&
  echo "  note: extras/sim/arduino/ does not exist yet: host compiles of the Arduino adapter headers are skipped"

jobs="$B/jobs.txt"
: >"$jobs"
for h in $headers; do
  case "$h" in
    encoderless/arduino/*) targets="avr-arduino" ;;
    Encoderless.h) targets="host-c++11 host-c++17 avr avr-arduino" ;;
    *) targets="host-c++11 host-c++17 avr" ;;
  esac
  case "$h" in
    encoderless/arduino/* | Encoderless.h) [ "$have_sim_arduino" = 1 ] && targets="$targets host-arduino" ;;
  esac
  for t in $targets; do echo "$t $h" >>"$jobs"; done
done
cd "$ROOT" || exit 1  # so compiler messages name files as src/...
xargs -P "$JOBS" -n 2 bash -c 'compile "$@"' _ <"$jobs"

while read -r t h; do
  id="$t@$(echo "$h" | tr '/' '_')"
  if [ "$(cat "$B/$id.rc" 2>/dev/null)" = 0 ]; then
    echo "RESULT PASS header:$t:src/$h"
  else
    # Show the compiler's own words, with paths made relative to the repository.
    sed "s|$ROOT/||g" "$B/$id.log" | grep -E 'error|warning' | head -8 | sed 's/^/    /'
    first="$(sed "s|$ROOT/||g" "$B/$id.log" | grep -m1 -E 'error' || echo "compiler failed (log: $B/$id.log)")"
    echo "RESULT FAIL header:$t:src/$h: does not compile alone: $first"
  fi
done <"$jobs"

# ---- rules ----
sources="$(find src -type f \( -name '*.h' -o -name '*.hpp' -o -name '*.cpp' -o -name '*.c' \) | LC_ALL=C sort)"

# Code without comments, string and character literals, line numbers kept: "file:line:code".
strip_code() {
  awk '
    FNR == 1 { incomment = 0 }
    {
      out = ""; s = $0; n = length(s); i = 1
      while (i <= n) {
        c = substr(s, i, 1); d = substr(s, i, 2)
        if (incomment) { if (d == "*/") { incomment = 0; i += 2 } else i++; continue }
        if (d == "/*") { incomment = 1; i += 2; continue }
        if (d == "//") break
        if (c == "\"" || c == "\047") {
          q = c; i++
          while (i <= n && substr(s, i, 1) != q) { if (substr(s, i, 1) == "\\") i++; i++ }
          i++; out = out q q; continue
        }
        out = out c; i++
      }
      print FILENAME ":" FNR ":" out
    }' "$@"
}

rule() {  # rule NAME MESSAGE < offending lines
  local name="$1" msg="$2" hits
  hits="$(cat)"
  if [ -z "$hits" ]; then
    echo "RESULT PASS rule:$name"
  else
    echo "$hits" | head -20 | sed 's/^/    /'
    echo "RESULT FAIL rule:$name: $msg: $(echo "$hits" | cut -d: -f1,2 | head -5 | tr '\n' ' ')"
  fi
}

# shellcheck disable=SC2086
{
  # <cmath>, <cstdint>, <algorithm>, <new>...: any angle include without ".h".
  grep -nE '^[[:space:]]*#[[:space:]]*include[[:space:]]*<[^>.]+>' $sources
} | rule no-stl-headers "C++ standard library header (does not exist on AVR; use <math.h>, <stdint.h>...)"

arduino_headers='Arduino|WProgram|Wire|Servo|EEPROM|SPI|SoftwareSerial|HardwareSerial|Print|Printable|Stream|WString|USBAPI|pins_arduino|wiring_private'
{
  for f in $sources; do
    case "$f" in src/encoderless/arduino/* | src/Encoderless.h) continue ;; esac
    grep -nHE "^[[:space:]]*#[[:space:]]*include[[:space:]]*[<\"]($arduino_headers)\.h[>\"]" "$f"
  done
} | rule arduino-headers-only-in-adapters "Arduino header outside src/encoderless/arduino/"

# shellcheck disable=SC2086
{
  # placement new (`new (where) T`, `operator new(size_t, tag, void*)`) allocates nothing: allowed
  strip_code $sources | grep -E ':[0-9]+:.*(\b(malloc|calloc|realloc)[[:space:]]*\(|\bnew\b|\bthrow\b|\btry[[:space:]]*\{|\bcatch[[:space:]]*\()' \
    | grep -vE 'operator new[[:space:]]*\(|\bnew[[:space:]]*\('
} | rule no-heap-no-exceptions "heap allocation or exceptions (malloc, new, throw, try/catch)"
exit 0
