#!/usr/bin/env bash
# The Library Manager rules (extras/tools/check-library, our stand-in for arduino-lint) on this
# repository, then the checker's own tests (extras/tools/test-check-library).
set -uo pipefail
ROOT="${EL_ROOT:?run through test/run}"
out="$("$ROOT/extras/tools/check-library" "$ROOT" 2>&1)"
status=$?
echo "$out" | grep '^WARNING' | sed 's/^/    /'
if [ "$status" = 0 ]; then
  echo "RESULT PASS library-check"
else
  echo "$out" | grep -v '^WARNING' | sed 's/^/    /'
  echo "RESULT FAIL library-check: $(echo "$out" | grep '^ERROR' | sed 's/^ERROR //' | head -3 | paste -sd ';' -)"
fi
"$ROOT/extras/tools/test-check-library" 2>&1
