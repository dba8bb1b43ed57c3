#!/usr/bin/env bash
# shared_data.sh TOOL DATA_DIR WORK_DIR: `animopt optimize` with default options exits 0
# on every .glb and .gltf of DATA_DIR and writes a file that `animopt inspect` loads;
# a .glb output of a .glb is never larger than its input.
# Exits 77 (skipped) when DATA_DIR is absent.
set -u
tool="$1"; data="$2"; work="$3"
[[ -d "$data" ]] || { echo "skipped: no $data"; exit 77; }
mkdir -p "$work"
count=0; failed=0
for input in "$data"/*.glb "$data"/*.gltf; do
  [[ -e "$input" ]] || continue
  name=$(basename "$input"); out="$work/${name%.*}.out.glb"
  if ! "$tool" optimize "$input" -o "$out" -q; then echo "FAIL: optimize $name exited $?"; failed=$((failed + 1)); continue; fi
  if ! "$tool" inspect "$out" > /dev/null; then echo "FAIL: output of $name does not load"; failed=$((failed + 1)); fi
  if [[ "$name" == *.glb ]] && [[ $(stat -c %s "$out") -gt $(stat -c %s "$input") ]]; then
    echo "FAIL: output of $name is larger than its input"; failed=$((failed + 1))
  fi
  count=$((count + 1))
done
echo "$count files optimized, $failed failed"
[[ $count -gt 0 && $failed -eq 0 ]]
