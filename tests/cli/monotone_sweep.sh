#!/usr/bin/env bash
# monotone_sweep.sh TOOL ROOT WORK_DIR: issue 22's "the size-error curve is monotone" as a
# test. scripts/check-monotone sweeps the motion-capture files of ../shared/data (left out
# where absent), samples/walker.glb and two generated takes (bench/make_mocap next to TOOL)
# over 34 log-spaced bounds from 0.001% to 2%, and fails where a looser bound writes more
# animation bytes than a tighter one. Not registered in CMake until it passes (see
# tests/cli/CMakeLists.txt). Exits 77 (skipped) without node.
set -u
tool="$1"; root="$2"; work="$3"
command -v node > /dev/null || { echo "skipped: no node"; exit 77; }
mkdir -p "$work/monotone"
ANIMOPT="$tool" node "$root/scripts/check-monotone" --out "$work/monotone"
