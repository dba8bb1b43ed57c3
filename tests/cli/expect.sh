#!/usr/bin/env bash
# expect.sh EXIT_CODE REGEX [--absent FILE] -- COMMAND...
# Runs COMMAND; passes when it exits with EXIT_CODE, its stdout+stderr matches the
# extended REGEX, and (with --absent) FILE does not exist afterwards.
set -u
want="$1"; regex="$2"; shift 2
absent=""
if [[ "$1" == "--absent" ]]; then absent="$2"; shift 2; fi
[[ "$1" == "--" ]] && shift
[[ -n "$absent" ]] && rm -f "$absent"
out="$("$@" 2>&1)"
code=$?
echo "$out"
if [[ "$code" != "$want" ]]; then echo "FAIL: exit code $code, expected $want"; exit 1; fi
if ! grep -E -q -- "$regex" <<<"$out"; then echo "FAIL: output does not match /$regex/"; exit 1; fi
if [[ -n "$absent" && -e "$absent" ]]; then echo "FAIL: $absent was written"; exit 1; fi
if [[ "$want" != 0 && "$want" != 5 ]]; then
  lines=$(grep -c . <<<"$out")
  if [[ "$lines" != 1 ]]; then echo "FAIL: $lines lines of output, expected one error line"; exit 1; fi
fi
exit 0
