#!/usr/bin/env bash
# equal_error.sh TOOL ROOT WORK_DIR: issue 22's measure as a test. scripts/compare-equal-error
# --check runs each installed peer (Debian gltfpack, npm gltfpack and gltfpack -af 0,
# gltf-transform resample) on the motion-capture files of ../shared/data, samples/walker.glb
# and two generated takes (bench/make_mocap next to TOOL), measures the peer's world error,
# runs animopt at that error (defaults and --drop-rest-channels) and at 0.1%, and fails when
# an animopt output breaks its bound. It does not assert issue 22's targets (bytes <= 0.8x,
# cost <= 1.0x the peer's, median at 0.1% <= 0.5): they are not met yet (--check-targets).
# Exits 77 (skipped) without ../shared/data, node, or any peer.
set -u
tool="$1"; root="$2"; work="$3"
[[ -d "$root/../shared/data" ]] || { echo "skipped: no $root/../shared/data"; exit 77; }
command -v node > /dev/null || { echo "skipped: no node"; exit 77; }
mkdir -p "$work/equal_error"
ANIMOPT="$tool" node "$root/scripts/compare-equal-error" --check --out "$work/equal_error"
