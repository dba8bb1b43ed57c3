#!/usr/bin/env bash
# compress_equal_error.sh TOOL ROOT WORK_DIR: issue 23's measure as a test. scripts/compare-compressed
# --check --quick runs npm gltfpack -cc on the motion-capture files of ../shared/data and
# samples/walker.glb, measures its world error, runs animopt optimize --compress at that error
# (defaults and --drop-rest-channels) and at 0.1%, and fails when an animopt output breaks its
# bound or a run fails. --quick keeps it near 25 s (the full run, with both gltfpacks, --draco and
# the generated takes, takes about 3.5 minutes: scripts/compare-compressed). It does not assert
# issue 23's targets (file bytes <= 0.8x where both keep the same nodes, encoded animation bytes
# <= 0.7x gltfpack -cc's): they are not met yet (--check-targets).
# Without ../shared/data only walker runs. Exits 77 (skipped) without node, npm gltfpack, or an
# animopt that knows optimize --compress (main before issue 23's --compress is merged).
set -u
tool="$1"; root="$2"; work="$3"
command -v node > /dev/null || { echo "skipped: no node"; exit 77; }
"$tool" optimize --help | grep -q -- --compress || { echo "skipped: $tool has no optimize --compress (issue 23)"; exit 77; }
mkdir -p "$work/compress_equal_error"
ANIMOPT="$tool" node "$root/scripts/compare-compressed" --check --quick --out "$work/compress_equal_error"
