#!/usr/bin/env bash
# run_malformed.sh TOOL MAKER WORKDIR
# Writes the malformed-input cases with MAKER into WORKDIR, then runs
# `TOOL optimize CASE -o WORKDIR/out/NAME.glb` on each case of WORKDIR/cases.tsv
# (format: make_malformed.cpp) and checks the exact outcome:
# - failures: the exit code; exactly one stderr line, starting with
#   "error: CASE: " and matching the case's extended regex; no output file and no
#   `*.animopt-*` temporary file left behind;
# - successes: exit 0; `TOOL inspect` loads the output; the warning regex (if any)
#   matches a stderr line and no stderr line is an error; the extra checks
#   (`compare`: TOOL compare CASE OUT exits 0; `maker`: MAKER --check NAME OUT).
# A run over 30 s counts as a hang, an exit by signal as a crash.
# Prints one line a case, then `N passed, M failed`; exits 1 on any failure.
set -u
if [[ $# -ne 3 ]]; then
  echo "usage: run_malformed.sh TOOL MAKER WORKDIR" >&2
  exit 2
fi
tool="$1"; maker="$2"; work="$3"
export LC_ALL=C

rm -rf "$work"
mkdir -p "$work/out" "$work/log"
if ! "$maker" "$work" >"$work/log/maker.txt" 2>&1; then
  cat "$work/log/maker.txt"
  echo "0 passed, 1 failed"
  exit 1
fi
work="$(cd "$work" && pwd)"

passed=0
failed=0
while IFS=$'\t' read -r name file want regex warning checks; do
  [[ -z "$name" ]] && continue
  in="$work/$file"
  out="$work/out/$name.glb"
  log="$work/log/$name"
  rm -f "$out"
  timeout 30 "$tool" optimize "$in" -o "$out" >"$log.stdout" 2>"$log.stderr"
  code=$?
  problems=()
  if [[ $code -eq 124 ]]; then
    problems+=("hang: still running after 30 s")
  elif [[ $code -gt 128 ]]; then
    problems+=("crash: killed by signal $((code - 128))")
  fi
  [[ $code -ne $want ]] && problems+=("exit code $code, expected $want")
  mapfile -t lines <"$log.stderr"
  if [[ "$regex" != "ok" ]]; then
    if [[ ${#lines[@]} -ne 1 ]]; then
      problems+=("${#lines[@]} stderr lines, expected 1: $(head -c 300 "$log.stderr" | tr '\n' '|')")
    fi
    line="${lines[0]-}"
    if [[ "$line" != "error: $in: "* ]]; then
      problems+=("stderr does not start with 'error: $in: ': $line")
    elif ! grep -E -q -- "$regex" <<<"$line"; then
      problems+=("message does not match /$regex/: ${line#"error: $in: "}")
    fi
    [[ -e "$out" ]] && problems+=("an output file was left behind")
    leftover=$(find "$work/out" "$(dirname "$in")" -maxdepth 1 -name '*.animopt-*' 2>/dev/null | head -1)
    [[ -n "$leftover" ]] && problems+=("a temporary file was left behind: $leftover") && rm -f "$leftover"
  else
    if grep -q '^error' "$log.stderr"; then
      problems+=("error on stderr: $(grep -m1 '^error' "$log.stderr")")
    fi
    if [[ "$warning" != "-" ]] && ! grep -E -q -- "$warning" "$log.stderr"; then
      problems+=("no stderr line matches /$warning/")
    fi
    if [[ ! -f "$out" ]]; then
      problems+=("no output file")
    else
      if ! timeout 30 "$tool" inspect "$out" >"$log.inspect" 2>&1; then
        problems+=("inspect cannot load the output: $(head -1 "$log.inspect")")
      fi
      IFS=',' read -r -a extra <<<"$checks"
      for check in "${extra[@]}"; do
        case "$check" in
          -) ;;
          compare)
            if ! timeout 60 "$tool" compare "$in" "$out" >"$log.compare" 2>&1; then
              problems+=("compare: $(grep -m1 -E 'error|ABOVE' "$log.compare" || head -1 "$log.compare")")
            fi ;;
          maker)
            if ! why=$("$maker" --check "$name" "$out" 2>&1); then problems+=("$why"); fi ;;
          *) problems+=("unknown check '$check'") ;;
        esac
      done
    fi
  fi
  if [[ ${#problems[@]} -eq 0 ]]; then
    passed=$((passed + 1))
    echo "PASS $name"
  else
    failed=$((failed + 1))
    detail=$(printf '%s; ' "${problems[@]}")
    echo "FAIL $name: ${detail%; }"
  fi
done <"$work/cases.tsv"

# The 50 MB cases are made at test time; do not keep them around.
rm -f "$work"/cases/whitespace_50mb*.gltf

echo "$passed passed, $failed failed"
[[ $failed -eq 0 ]]
