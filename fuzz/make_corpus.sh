#!/usr/bin/env bash
# Regenerates the committed seed corpora fuzz/corpus/<target>/ (deterministic).
# Needs a configured build-fuzz (scripts/fuzz does it); builds make_seed_corpus there.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${ANIMOPT_FUZZ_BUILD:-$root/build-fuzz}
cmake --build "$build" --target make_seed_corpus -j2 >/dev/null
rm -rf "$root/fuzz/corpus"
mkdir -p "$root"/fuzz/corpus/{fuzz_load_json,fuzz_load_glb,fuzz_pipeline,fuzz_simplify}
"$build/make_seed_corpus" "$root" "$root/fuzz/corpus"
du -sh "$root/fuzz/corpus"
