#!/usr/bin/env bash
# compare_bytes.sh TOOL ROOT WORK_DIR: issue 6's measure as a test. scripts/compare-bytes
# --check runs the peers (Debian gltfpack, npm gltfpack -af 0, gltf-transform resample)
# and animopt on every file of ../shared/data at a world bound of 0.1%, confirms every
# animopt output with animopt compare, and fails unless animopt is below the best peer
# that holds the bound on every file (with the defaults and with --drop-rest-channels)
# and the median ratio with --drop-rest-channels is at most 0.6.
# Exits 77 (skipped) without ../shared/data, node, or a peer.
set -u
tool="$1"; root="$2"; work="$3"
[[ -d "$root/../shared/data" ]] || { echo "skipped: no $root/../shared/data"; exit 77; }
command -v node > /dev/null || { echo "skipped: no node"; exit 77; }
if [[ ! -x "$root/tools/peers/node_modules/.bin/gltf-transform" ]]; then
  npm ci --prefix "$root/tools/peers" --no-audit --no-fund > "$work/peers-install.log" 2>&1 ||
    { echo "skipped: npm could not install tools/peers (see $work/peers-install.log)"; exit 77; }
fi
mkdir -p "$work/bytes"
ANIMOPT="$tool" node "$root/scripts/compare-bytes" --check --out "$work/bytes"
