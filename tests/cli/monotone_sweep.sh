#!/usr/bin/env bash
# monotone_sweep.sh TOOL ROOT WORK_DIR: issue 22's "for every bound of sweep from 0.001% to 2%,
# a looser bound never writes more bytes". scripts/check-monotone sweeps the motion-capture
# files of ../shared/data (left out where absent), samples/walker.glb and two generated takes
# (bench/make_mocap next to TOOL) over sweep's 12 default bounds from 0.001% to 2%, and fails
# where a looser row shows more animation bytes, or where a row taken from a tighter bound's
# output is not what `animopt optimize` writes at that bound (its animation bytes, by `inspect`)
# or breaks the row's own bound (`animopt compare --max-error`). At those 12 bounds optimize
# alone is monotone on the 8 files (2026-12-24), so the walker is swept again at 34 bounds,
# where optimize alone writes 27,202 bytes at 0.0251% and 26,536 at 0.0200%: the sweep must
# show the tighter output there, re-made and within (at least one such row, or the path is
# not exercised and this test says so). Exits 77 (skipped) without node.
set -u
tool="$1"; root="$2"; work="$3"
command -v node > /dev/null || { echo "skipped: no node"; exit 77; }
mkdir -p "$work/monotone"
ANIMOPT="$tool" node "$root/scripts/check-monotone" --steps 12 --out "$work/monotone" || exit 1
ANIMOPT="$tool" node "$root/scripts/check-monotone" --steps 34 --only walker.glb --out "$work/monotone" \
  --json "$work/monotone/walker34.json" || exit 1
node -e '
const j = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8"));
const ok = j.remade.filter((x) => x.ok).length;
console.log(`walker at 34 bounds: ${j.remade.length} row(s) from a tighter output, ${ok} re-made and within; optimize alone: ${j.alone.length} pair(s)`);
if (j.remade.length < 1) { console.log("FAIL: no row from a tighter output: the envelope is not exercised (update this test)"); process.exit(1); }
' "$work/monotone/walker34.json"
