#!/usr/bin/env bash
# shared_data.sh TOOL DATA_DIR WORK_DIR: `animopt optimize` with default options exits 0
# on every .glb and .gltf of DATA_DIR and writes a file that `animopt inspect` loads;
# a .glb output of a .glb is never larger than its input; its --html report page has a
# card per channel and no key above its tolerance; `animopt sweep --steps 3 --json`
# gives 3 rows, each within its bound; `compare --json` lists the moved nodes, worst
# first, within the bound; an asset in both .gltf and .glb takes the same animation bytes.
# Exits 77 (skipped) when DATA_DIR is absent.
set -u
tool="$1"; data="$2"; work="$3"
[[ -d "$data" ]] || { echo "skipped: no $data"; exit 77; }
mkdir -p "$work"
count=0; failed=0
declare -A bytes
for input in "$data"/*.glb "$data"/*.gltf; do
  [[ -e "$input" ]] || continue
  name=$(basename "$input"); out="$work/${name%.*}.out.glb"
  page="$work/${name%.*}.html"
  if ! "$tool" optimize "$input" -o "$out" --html "$page" -q; then echo "FAIL: optimize $name exited $?"; failed=$((failed + 1)); continue; fi
  if ! grep -q '<h2>Channels, worst first</h2>' "$page" || ! grep -q 'class="card"' "$page" || grep -q 'data-over="[1-9]' "$page"; then
    echo "FAIL: the report page of $name"; failed=$((failed + 1))
  fi
  if command -v node > /dev/null; then
    if ! "$tool" sweep "$input" --steps 3 --json > "$work/${name%.*}.sweep.json"; then
      echo "FAIL: sweep $name"; failed=$((failed + 1))
    elif ! node -e '
      const j = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8"));
      if (j.schema !== "animopt-sweep" || j.rows.length !== 3) process.exit(1);
      for (const r of j.rows) if (!(r.max_error <= r.tolerance * (1 + 1e-9)) || !(r.keys > 0 && r.keys <= j.keys_before && r.animation_bytes > 0)) process.exit(1);' \
        "$work/${name%.*}.sweep.json"; then
      echo "FAIL: the sweep rows of $name"; failed=$((failed + 1))
    fi
  fi
  if command -v node > /dev/null; then
    # compare --json lists every node that moved, largest error first, the first one
    # the animation's largest, all within the bound.
    "$tool" compare --json "$input" "$out" > "$work/${name%.*}.compare.json"
    if ! node -e '
      const j = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8"));
      if (!j.within) process.exit(1);
      for (const a of j.animations) {
        if (a.max_error > 0 && (a.nodes.length === 0 || a.nodes[0].max_error !== a.max_error)) process.exit(1);
        for (let i = 0; i < a.nodes.length; i++)
          if (!(a.nodes[i].max_error > 0 && a.nodes[i].max_error <= j.max_error) || (i > 0 && a.nodes[i].max_error > a.nodes[i - 1].max_error)) process.exit(1);
      }' "$work/${name%.*}.compare.json"; then
      echo "FAIL: compare --json nodes of $name"; failed=$((failed + 1))
    fi
  fi
  if ! inspected=$("$tool" inspect --json "$out"); then
    echo "FAIL: output of $name does not load"; failed=$((failed + 1))
  elif command -v node > /dev/null; then
    bytes[$name]=$(node -e 'console.log(JSON.parse(process.argv[1]).animation_bytes)' "$inspected")
  fi
  if [[ "$name" == *.glb ]] && [[ $(stat -c %s "$out") -gt $(stat -c %s "$input") ]]; then
    echo "FAIL: output of $name is larger than its input"; failed=$((failed + 1))
  fi
  count=$((count + 1))
done
# The same asset as .gltf and as .glb: the same animation bytes.
for name in "${!bytes[@]}"; do
  [[ "$name" == *.gltf ]] || continue
  twin="${name%.gltf}.glb"
  if [[ -n "${bytes[$twin]:-}" && "${bytes[$twin]}" != "${bytes[$name]}" ]]; then
    echo "FAIL: $name takes ${bytes[$name]} animation bytes, $twin ${bytes[$twin]}"; failed=$((failed + 1))
  fi
done
echo "$count files optimized, $failed failed"
[[ $count -gt 0 && $failed -eq 0 ]]
