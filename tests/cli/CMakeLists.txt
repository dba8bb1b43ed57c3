# Command-line tests: exit codes, one-line errors, nothing written on failure.
set(TOOL $<TARGET_FILE:animopt_cli>)
set(EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/expect.sh)
set(SAMPLES ${PROJECT_SOURCE_DIR}/samples)
set(WORK ${CMAKE_CURRENT_BINARY_DIR}/work)
file(MAKE_DIRECTORY ${WORK})
file(WRITE ${WORK}/not_json.gltf "this is not json")
file(WRITE ${WORK}/empty.glb "")
file(WRITE ${WORK}/bad_magic.glb "glTF\\x01\\x00\\x00\\x00")
file(WRITE ${WORK}/no_asset.gltf "{\"nodes\":[]}")
file(WRITE ${WORK}/bad_index.gltf "{\"asset\":{\"version\":\"2.0\"},\"animations\":[{\"name\":\"Walk\",\"channels\":[{\"sampler\":5,\"target\":{\"node\":0,\"path\":\"rotation\"}}],\"samplers\":[]}],\"nodes\":[{}]}")
file(WRITE ${WORK}/required_ext.gltf "{\"asset\":{\"version\":\"2.0\"},\"extensionsUsed\":[\"EXT_future\"],\"extensionsRequired\":[\"EXT_future\"]}")

function(cli_test name code regex)
  add_test(NAME cli.${name} COMMAND ${EXPECT} ${code} "${regex}" ${ARGN})
endfunction()

cli_test(help 0 "optimize" -- ${TOOL} --help)
cli_test(version 0 "0\\.1\\.0" -- ${TOOL} --version)
cli_test(no_command 1 "^error: " -- ${TOOL})
cli_test(unknown_option 1 "^error: .*--frobnicate" -- ${TOOL} optimize ${SAMPLES}/walker.glb -o ${WORK}/x.glb --frobnicate)
cli_test(unknown_command 1 "^error: " -- ${TOOL} frobnicate)
cli_test(bad_tolerance 1 "^error: --translation-tolerance: 'abc'" --absent ${WORK}/t1.glb -- ${TOOL} optimize ${SAMPLES}/walker.glb -o ${WORK}/t1.glb --translation-tolerance abc)
cli_test(negative_tolerance 1 "^error: --translation-tolerance: '-1%'" --absent ${WORK}/t2.glb -- ${TOOL} optimize ${SAMPLES}/walker.glb -o ${WORK}/t2.glb --translation-tolerance -1%)
cli_test(rotation_range 1 "^error: --rotation-tolerance" --absent ${WORK}/t3.glb -- ${TOOL} optimize ${SAMPLES}/walker.glb -o ${WORK}/t3.glb --rotation-tolerance 200)
cli_test(nan_tolerance 1 "^error: " --absent ${WORK}/t4.glb -- ${TOOL} optimize ${SAMPLES}/walker.glb -o ${WORK}/t4.glb --rotation-tolerance nan)
cli_test(bad_criterion 1 "^error: .*criterion" -- ${TOOL} optimize ${SAMPLES}/walker.glb -o ${WORK}/t5.glb --criterion best)
cli_test(no_output 1 "^error: optimize: -o OUT, --out-dir DIR or --in-place is required" -- ${TOOL} optimize ${SAMPLES}/walker.glb)
cli_test(bad_extension 1 "must end in .gltf or .glb" -- ${TOOL} optimize ${SAMPLES}/walker.glb -o ${WORK}/x.obj)
cli_test(missing_file 2 "^error: .*missing.glb: cannot open: No such file" --absent ${WORK}/m.glb -- ${TOOL} optimize ${WORK}/missing.glb -o ${WORK}/m.glb)
cli_test(directory 1 "^error: optimize: -o names one output; with several inputs or a folder use --out-dir DIR" --absent ${WORK}/d.glb -- ${TOOL} optimize ${WORK} -o ${WORK}/d.glb)
cli_test(directory_as_file 2 "^error: .*: is a directory" --absent ${WORK}/d.glb -- ${TOOL} inspect ${WORK})
cli_test(not_json 2 "^error: .*not_json.gltf: invalid JSON" --absent ${WORK}/nj.glb -- ${TOOL} optimize ${WORK}/not_json.gltf -o ${WORK}/nj.glb)
cli_test(empty 2 "^error: .*empty.glb: the file is empty" --absent ${WORK}/e.glb -- ${TOOL} optimize ${WORK}/empty.glb -o ${WORK}/e.glb)
cli_test(no_asset 2 "^error: .*no_asset.gltf: " --absent ${WORK}/na.glb -- ${TOOL} inspect ${WORK}/no_asset.gltf)
cli_test(bad_sampler_index 2 "^error: .*animation 0 'Walk', channel 0: sampler index 5 out of range" --absent ${WORK}/bi.glb -- ${TOOL} optimize ${WORK}/bad_index.gltf -o ${WORK}/bi.glb)
cli_test(required_extension 3 "^error: .*required extension EXT_future is not supported" --absent ${WORK}/re.glb -- ${TOOL} optimize ${WORK}/required_ext.gltf -o ${WORK}/re.glb)
cli_test(overwrite_input 1 "refusing to write over it" -- ${TOOL} optimize ${SAMPLES}/walker.glb -o ${SAMPLES}/walker.glb)
cli_test(output_dir_missing 4 "^error: .*cannot create a temporary file" -- ${TOOL} optimize ${SAMPLES}/walker.glb -o ${WORK}/no/such/dir/x.glb)
cli_test(optimize_walker 0 "walker.glb: .* -> .* file, .* animation, keys 9870 -> [0-9]+ .*max error .*rotation" -- ${TOOL} optimize ${SAMPLES}/walker.glb -o ${WORK}/walker_out.glb)
cli_test(optimize_verbose 0 "animation 0 'Walk' +rotation +24 " -- ${TOOL} optimize ${SAMPLES}/walker.glb -o ${WORK}/walker_v.gltf -v)
cli_test(copy 0 "rigid.gltf -> .*rigid_copy.glb" -- ${TOOL} copy ${SAMPLES}/rigid.gltf ${WORK}/rigid_copy.glb)
cli_test(inspect 0 "animation 0 'Walk': 26 channels, 26 samplers, 9386 keys" -- ${TOOL} inspect ${SAMPLES}/walker.glb)
cli_test(inspect_json 0 "\"schema\": \"animopt-inspect\"" -- ${TOOL} inspect --json ${SAMPLES}/walker.glb)
# The animation cost (docs/bytes.md, "Measures"): bytes 159864 plus 6940 of JSON.
cli_test(inspect_cost 0 "\"animation_cost\": 166804," -- ${TOOL} inspect --json ${SAMPLES}/walker.glb)
cli_test(inspect_cost_text 0 "animation bytes 156.1 KiB, animation cost 162.9 KiB \\(the bytes plus 6.8 KiB of JSON\\)" -- ${TOOL} inspect ${SAMPLES}/walker.glb)

# External images go along when the output is in another folder.
file(MAKE_DIRECTORY ${WORK}/images/tex ${WORK}/images_out)
file(WRITE ${WORK}/images/tex/a%20b.png "not really a png")
file(WRITE ${WORK}/images/with_image.gltf "{\"asset\":{\"version\":\"2.0\"},\"images\":[{\"uri\":\"tex/a%2520b.png\"}],\"textures\":[{\"source\":0}]}")
add_test(NAME cli.copy_external_image
  COMMAND sh -c "rm -rf '${WORK}/images_out/tex' && '${TOOL}' copy '${WORK}/images/with_image.gltf' '${WORK}/images_out/copy.gltf' && cmp '${WORK}/images/tex/a%20b.png' '${WORK}/images_out/tex/a%20b.png'")
# --in-place writes over the input, atomically; through a symlink without it, refused.
add_test(NAME cli.in_place
  COMMAND sh -c "cp '${SAMPLES}/rigid.gltf' '${WORK}/inplace.gltf' && '${TOOL}' optimize '${WORK}/inplace.gltf' --in-place -q && '${TOOL}' compare '${SAMPLES}/rigid.gltf' '${WORK}/inplace.gltf' && ! cmp -s '${SAMPLES}/rigid.gltf' '${WORK}/inplace.gltf' && ! ls '${WORK}' | grep -q animopt-")
add_test(NAME cli.symlink_to_input
  COMMAND sh -c "cp '${SAMPLES}/rigid.gltf' '${WORK}/linked.gltf' && ln -sf '${WORK}/linked.gltf' '${WORK}/link.gltf' && '${TOOL}' optimize '${WORK}/linked.gltf' -o '${WORK}/link.gltf'; test $? -eq 1 && cmp '${SAMPLES}/rigid.gltf' '${WORK}/linked.gltf'")

add_test(NAME cli.shared_data COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/shared_data.sh ${TOOL} ${ANIMOPT_SHARED_DATA_DIR} ${WORK}/shared)
set_tests_properties(cli.shared_data PROPERTIES SKIP_RETURN_CODE 77)

# The world-space bound: compare is the gate (0 within, 5 above).
cli_test(mixed_bounds 1 "^error: --max-error.*cannot be combined" --absent ${WORK}/mb.glb -- ${TOOL} optimize ${SAMPLES}/walker.glb -o ${WORK}/mb.glb --max-error 0.1% --rotation-tolerance 1)
cli_test(preset_and_bound 1 "^error: --preset and --max-error" -- ${TOOL} optimize ${SAMPLES}/walker.glb -o ${WORK}/pb.glb --max-error 0.1% --preset web)
cli_test(bad_joint_error 1 "^error: --joint-error: 'Hand' is not PATTERN=BOUND" -- ${TOOL} optimize ${SAMPLES}/walker.glb -o ${WORK}/bj.glb --joint-error Hand)
cli_test(bad_preset 1 "^error: .*preset" -- ${TOOL} optimize ${SAMPLES}/walker.glb -o ${WORK}/bp.glb --preset cinema)
cli_test(optimize_world 0 "world error .* within 0.00161" -- ${TOOL} optimize ${SAMPLES}/walker.glb -o ${WORK}/world.glb)
# --effort fast: the guided search for every animation (tests/pipeline/effort_test.cpp pins it).
cli_test(optimize_effort_fast 0 "walker.glb: .* 156.1 KiB -> 19.0 KiB .*animation, keys 9870 -> 1312 .*within 0.00161" -- ${TOOL} optimize ${SAMPLES}/walker.glb -o ${WORK}/fast.glb --effort fast)
cli_test(bad_effort 1 "^error: --effort: slow not in \\{fast,full\\}" --absent ${WORK}/be.glb -- ${TOOL} optimize ${SAMPLES}/walker.glb -o ${WORK}/be.glb --effort slow)
# The report page: written with the output; one input only.
add_test(NAME cli.optimize_html
  COMMAND sh -c "rm -f '${WORK}/report.html' && '${TOOL}' optimize '${SAMPLES}/walker.glb' -o '${WORK}/report.glb' --html '${WORK}/report.html' -q && grep -q '<h2>Channels, worst first</h2>' '${WORK}/report.html' && test $(grep -c 'class=\"card\"' '${WORK}/report.html') -eq 30")
cli_test(optimize_html_batch 1 "^error: optimize: --html writes the page of one input" -- ${TOOL} optimize ${SAMPLES}/walker.glb ${SAMPLES}/rigid.gltf --out-dir ${WORK}/html_batch --html ${WORK}/batch.html)
cli_test(optimize_html_bad_path 4 "^error: [^ ]*no/such/dir/r.html: cannot create a temporary file" -- ${TOOL} optimize ${SAMPLES}/walker.glb -o ${WORK}/hb.glb --html ${WORK}/no/such/dir/r.html)
# --compress: inspect, compare, a corrupt stream refused, three.js's MeshoptDecoder in Chromium.
add_test(NAME cli.meshopt COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/meshopt_test.sh ${TOOL} ${PROJECT_SOURCE_DIR} ${WORK})
set_tests_properties(cli.meshopt PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
add_test(NAME cli.report_browser COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report_browser.sh ${TOOL} ${PROJECT_SOURCE_DIR} ${WORK} ${ANIMOPT_SHARED_DATA_DIR})
set_tests_properties(cli.report_browser PROPERTIES SKIP_RETURN_CODE 77)
# Issue 6: fewer animation bytes than the best peer at the same world bound.
add_test(NAME cli.compare_bytes COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/compare_bytes.sh ${TOOL} ${PROJECT_SOURCE_DIR} ${WORK})
set_tests_properties(cli.compare_bytes PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
# Issue 22: sweep --peers puts every peer's point on or above animopt's curve (animopt at
# exactly the peer's error writes at most its bytes), on every file of ../shared/data.
add_test(NAME cli.sweep_peers COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sweep_peers.sh ${TOOL} ${PROJECT_SOURCE_DIR} ${WORK})
set_tests_properties(cli.sweep_peers PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
# Issue 22: animopt at each peer's own measured error never breaks that bound (the targets
# of the issue are measured by the same script, --check-targets, and not asserted yet).
add_test(NAME cli.equal_error COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/equal_error.sh ${TOOL} ${PROJECT_SOURCE_DIR} ${WORK})
set_tests_properties(cli.equal_error PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
# Issue 23: animopt optimize --compress at gltfpack -cc's own measured error (and at 0.1%) never
# breaks that bound (scripts/compare-compressed --check --quick; the targets, --check-targets,
# are measured and not asserted yet: docs/bytes.md, "Compressed, at gltfpack -cc's own error").
add_test(NAME cli.compress_equal_error COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/compress_equal_error.sh ${TOOL} ${PROJECT_SOURCE_DIR} ${WORK})
set_tests_properties(cli.compress_equal_error PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
# Issue 22: in sweep a looser bound never shows more bytes, and each row taken from a tighter
# bound's output is that output, within the row's bound (scripts/check-monotone --steps 12).
add_test(NAME cli.monotone_sweep COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/monotone_sweep.sh ${TOOL} ${PROJECT_SOURCE_DIR} ${WORK})
set_tests_properties(cli.monotone_sweep PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
add_test(NAME cli.compare_within COMMAND ${EXPECT} 0 "vs .*world.glb: reference size 1.609.*: within" -- ${TOOL} compare ${SAMPLES}/walker.glb ${WORK}/world.glb)
set_tests_properties(cli.compare_within PROPERTIES DEPENDS cli.optimize_world)
add_test(NAME cli.compare_above COMMAND ${EXPECT} 5 "ABOVE" -- ${TOOL} compare ${SAMPLES}/walker.glb ${WORK}/web.glb --max-error 0.01%)
add_test(NAME cli.compare_prepare_web COMMAND ${TOOL} optimize ${SAMPLES}/walker.glb -o ${WORK}/web.glb --preset web -q)
set_tests_properties(cli.compare_above PROPERTIES DEPENDS cli.compare_prepare_web)
cli_test(compare_json 0 "\"schema\": \"animopt-compare\"" -- ${TOOL} compare --json ${SAMPLES}/rigid.gltf ${SAMPLES}/rigid.gltf)
cli_test(compare_missing 2 "^error: .*nothing.glb: cannot open" -- ${TOOL} compare ${SAMPLES}/rigid.gltf ${WORK}/nothing.glb)

# Key postures.
cli_test(keyposes_count 0 "level 3: 16 postures, error .*uniform" -- ${TOOL} keyposes ${SAMPLES}/walker.glb --count 16 --levels 4)
cli_test(keyposes_least 0 "level 0: 12 postures, error 0.2503 .*uniform 0.3052 .*split 0.4318" -- ${TOOL} keyposes ${SAMPLES}/walker.glb --count 12)
cli_test(keyposes_least_json 0 "\"selection\": \"min-error\"" -- ${TOOL} keyposes ${SAMPLES}/walker.glb --count 12 --json)
cli_test(keyposes_name 0 "animation 1 'Wave'" -- ${TOOL} keyposes ${SAMPLES}/walker.glb --animation Wave --count 8 --uniform)
cli_test(keyposes_json 0 "\"schema\": \"animopt-keyposes\"" -- ${TOOL} keyposes ${SAMPLES}/walker.glb --max-error 1% --json)
cli_test(keyposes_both 1 "^error: keyposes: give --max-error E or --count N, not both" -- ${TOOL} keyposes ${SAMPLES}/walker.glb --count 8 --max-error 1%)
cli_test(keyposes_no_animation 1 "^error: --animation: no animation named 'Run'" -- ${TOOL} keyposes ${SAMPLES}/walker.glb --animation Run --count 8)
cli_test(keyposes_bad_count 1 "^error: --count: must be at least 2" -- ${TOOL} keyposes ${SAMPLES}/walker.glb --count 1)
cli_test(keyposes_gltf 0 "level" -- ${TOOL} keyposes ${SAMPLES}/walker.glb --count 12 --gltf ${WORK}/keyposes.glb)
add_test(NAME cli.keyposes_svg_renders COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/render_svg.sh ${TOOL} ${SAMPLES}/walker.glb ${WORK}/render)
set_tests_properties(cli.keyposes_svg_renders PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)

# --max-memory: refused before allocating, with the estimate in the message.
cli_test(max_memory_file 2 "^error: .*walker.glb: file of 257888 bytes exceeds the limit of .* bytes \\(--max-memory / 3\\)" --absent ${WORK}/mm.glb -- ${TOOL} optimize ${SAMPLES}/walker.glb -o ${WORK}/mm.glb --max-memory 300K)
file(WRITE ${WORK}/huge_counts.gltf "{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":8,\"uri\":\"data:application/octet-stream;base64,AAAAAAAAAAA=\"}],\"bufferViews\":[{\"buffer\":0,\"byteLength\":8}],\"accessors\":[{\"componentType\":5126,\"count\":1000000000,\"type\":\"SCALAR\"},{\"componentType\":5126,\"count\":1000000000,\"type\":\"VEC4\"}],\"nodes\":[{}],\"animations\":[{\"channels\":[{\"sampler\":0,\"target\":{\"node\":0,\"path\":\"rotation\"}}],\"samplers\":[{\"input\":0,\"output\":1}]}]}")
cli_test(max_memory_curves 2 "^error: .*huge_counts.gltf: accessor 1: 15258 MiB of animation data; loading needs about 19073 MiB, more than the memory limit of 4096 MiB \\(--max-memory\\)" --absent ${WORK}/mm2.glb -- ${TOOL} optimize ${WORK}/huge_counts.gltf -o ${WORK}/mm2.glb)
cli_test(max_memory_bad 1 "^error: --max-memory: '12X' is not a size" -- ${TOOL} inspect ${SAMPLES}/walker.glb --max-memory 12X)

# Fuzz findings as regressions (fuzz/findings/README.md).
set(FINDINGS ${PROJECT_SOURCE_DIR}/fuzz/findings/fuzz_pipeline)
add_test(NAME cli.fuzz_requantized_rotation
  COMMAND sh -c "'${TOOL}' optimize '${FINDINGS}/world-bound-requantized-int8-rotation.gltf' -o '${WORK}/fz1.glb' -q 2>/dev/null && '${TOOL}' compare '${FINDINGS}/world-bound-requantized-int8-rotation.gltf' '${WORK}/fz1.glb'")
cli_test(fuzz_fallback_bufferview 2 "^error: .*: bufferView 2: bytes 0..160 exceed buffer 1 \\(1 bytes\\)" --absent ${WORK}/fz2.glb -- ${TOOL} optimize ${FINDINGS}/save-fails-bufferview-exceeds-fallback-buffer.gltf -o ${WORK}/fz2.glb)
add_test(NAME cli.fuzz_cubic_tangent_overflow
  COMMAND sh -c "'${TOOL}' optimize '${FINDINGS}/cubic-tangent-overflow.glb' -o '${WORK}/fz4.glb' -q 2>/dev/null && '${TOOL}' inspect '${WORK}/fz4.glb' > /dev/null && '${TOOL}' compare '${FINDINGS}/cubic-tangent-overflow.glb' '${WORK}/fz4.glb'")
add_test(NAME cli.fuzz_plan_share
  COMMAND sh -c "'${TOOL}' optimize '${FINDINGS}/world-plan-share-before-any-plan.glb' -o '${WORK}/fz3.glb' -q && '${TOOL}' compare '${FINDINGS}/world-plan-share-before-any-plan.glb' '${WORK}/fz3.glb'")

# Idempotent: an output optimized again at the same bound comes out byte for byte
# the same (also as .gltf + .bin), with a warning that says why; --reoptimize
# simplifies it again.
add_test(NAME cli.optimize_twice_same_bytes
  COMMAND sh -c "set -e; rm -rf '${WORK}/idem'; mkdir -p '${WORK}/idem/a' '${WORK}/idem/b'
    '${TOOL}' optimize '${SAMPLES}/walker.glb' -o '${WORK}/idem/a/w.glb' -q
    '${TOOL}' optimize '${WORK}/idem/a/w.glb' -o '${WORK}/idem/b/w.glb' 2>'${WORK}/idem/warn'
    cmp '${WORK}/idem/a/w.glb' '${WORK}/idem/b/w.glb'
    grep -q 'already optimized by animopt at the same bound' '${WORK}/idem/warn'
    '${TOOL}' optimize '${SAMPLES}/rigid.gltf' -o '${WORK}/idem/a/r.gltf' -q --drop-rest-channels
    '${TOOL}' optimize '${WORK}/idem/a/r.gltf' -o '${WORK}/idem/b/r.gltf' -q --drop-rest-channels
    cmp '${WORK}/idem/a/r.gltf' '${WORK}/idem/b/r.gltf'
    cmp '${WORK}/idem/a/r.bin' '${WORK}/idem/b/r.bin'
    '${TOOL}' optimize '${WORK}/idem/a/w.glb' -o '${WORK}/idem/b/w2.glb' --reoptimize -q
    ! cmp -s '${WORK}/idem/a/w.glb' '${WORK}/idem/b/w2.glb'")
cli_test(bad_method 1 "^error: --method: best not in" -- ${TOOL} optimize ${SAMPLES}/walker.glb -o ${WORK}/bm.glb --method best)
cli_test(method_criterion_conflict 1 "^error: --method optimal and --criterion lowe disagree" -- ${TOOL} optimize ${SAMPLES}/walker.glb -o ${WORK}/bm.glb --method optimal --criterion lowe)
cli_test(compare_methods 0 "methods at the same tolerances: rdp [0-9]+ keys, optimal [0-9]+ keys \\(efficiency of the split: [0-9.]+%\\)" -- ${TOOL} optimize ${SAMPLES}/rigid.gltf -o ${WORK}/cm.glb --compare-methods -v)
cli_test(draco 0 "draco: 1 primitives, mesh data [0-9]+ -> [0-9]+ bytes" -- ${TOOL} optimize ${SAMPLES}/walker.glb -o ${WORK}/walker_draco.glb --draco)
cli_test(draco_bits_range 1 "^error: --draco-position-bits: Value 40 not in range" -- ${TOOL} optimize ${SAMPLES}/walker.glb -o ${WORK}/wd.glb --draco --draco-position-bits 40)

# -j: the same bytes for every thread count (and without huge pages); the per-stage times in -v and --report.
add_test(NAME cli.threads_same_bytes
  COMMAND sh -c "set -e; rm -rf '${WORK}/threads'; mkdir -p '${WORK}/threads'
    '${TOOL}' optimize '${SAMPLES}/rigid.gltf' -o '${WORK}/threads/1.glb' -q -j 1
    '${TOOL}' optimize '${SAMPLES}/rigid.gltf' -o '${WORK}/threads/3.glb' -q -j 3
    '${TOOL}' optimize '${SAMPLES}/rigid.gltf' -o '${WORK}/threads/0.glb' -v --report '${WORK}/threads/r.json' > '${WORK}/threads/v.txt'
    cmp '${WORK}/threads/1.glb' '${WORK}/threads/3.glb'
    cmp '${WORK}/threads/1.glb' '${WORK}/threads/0.glb'
    ANIMOPT_HUGEPAGES=0 '${TOOL}' optimize '${SAMPLES}/rigid.gltf' -o '${WORK}/threads/small_pages.glb' -q
    cmp '${WORK}/threads/1.glb' '${WORK}/threads/small_pages.glb'
    grep -q 'time: optimize .* s (simplify .* s thread time, verify .* s), load .* s, curves .* s, write .* s' '${WORK}/threads/v.txt'
    grep -q '\"stages\"' '${WORK}/threads/r.json'
    if '${TOOL}' optimize '${SAMPLES}/rigid.gltf' -o '${WORK}/threads/x.glb' -j -1 2>/dev/null; then exit 1; fi")

# Batch mode: folders, --out-dir, --continue-on-error, the aggregate report, progress.
add_test(NAME cli.batch COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/batch_test.sh ${TOOL} ${SAMPLES} ${WORK})

# sweep: the table, JSON, the files it writes, and bad bounds.
cli_test(sweep_table 0 "rigid.gltf: reference size .*244 keys" -- ${TOOL} sweep ${SAMPLES}/rigid.gltf --from 0.01% --to 1% --steps 3)
cli_test(sweep_json 0 "\"schema\": \"animopt-sweep\"" -- ${TOOL} sweep ${SAMPLES}/rigid.gltf --steps 2 --json)
cli_test(sweep_bad_from 1 "^error: --from: '0%' is not a bound above 0" -- ${TOOL} sweep ${SAMPLES}/rigid.gltf --from 0%)
cli_test(sweep_from_above_to 1 "^error: sweep: --from is above --to" -- ${TOOL} sweep ${SAMPLES}/rigid.gltf --from 3 --to 1)
cli_test(sweep_bad_steps 1 "^error: .*--steps" -- ${TOOL} sweep ${SAMPLES}/rigid.gltf --steps 0)
cli_test(sweep_missing 2 "^error: .*missing.glb: cannot open" --absent ${WORK}/sw.svg -- ${TOOL} sweep ${WORK}/missing.glb --svg ${WORK}/sw.svg)
add_test(NAME cli.sweep_files COMMAND bash -c "rm -f '${WORK}/sw1.svg' '${WORK}/sw1.csv' && '${TOOL}' sweep '${SAMPLES}/rigid.gltf' --steps 2 --svg '${WORK}/sw1.svg' --csv '${WORK}/sw1.csv' > /dev/null && head -c 4 '${WORK}/sw1.svg' | grep -q '<svg' && test $(wc -l < '${WORK}/sw1.csv') -eq 3")
cli_test(sweep_no_peers 0 "warning: --peers: neither gltfpack nor gltf-transform is on PATH" -- env PATH=/nonexistent ${TOOL} sweep ${SAMPLES}/rigid.gltf --steps 1 --peers)

# view: pages checked in headless Chromium (skipped without it or the node modules);
# bad input gives one error line and writes nothing.
add_test(NAME cli.view COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/view_test.sh samples ${TOOL} ${PROJECT_SOURCE_DIR} ${WORK})
add_test(NAME cli.view_shared_data
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/view_test.sh shared ${TOOL} ${PROJECT_SOURCE_DIR} ${WORK} ${ANIMOPT_SHARED_DATA_DIR})
set_tests_properties(cli.view cli.view_shared_data PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
file(WRITE ${WORK}/view_not_a_folder "x")
cli_test(view_missing 2 "^error: .*missing.glb: cannot open: No such file" --absent ${WORK}/vm.view -- ${TOOL} view ${WORK}/missing.glb ${SAMPLES}/walker.glb -o ${WORK}/vm.view)
cli_test(view_malformed 2 "^error: .*not_json.gltf: invalid JSON" --absent ${WORK}/vj.view -- ${TOOL} view ${SAMPLES}/walker.glb ${WORK}/not_json.gltf -o ${WORK}/vj.view)
cli_test(view_unknown_option 1 "^error: .*--frobnicate" -- ${TOOL} view ${SAMPLES}/walker.glb ${SAMPLES}/walker.glb --frobnicate)
cli_test(view_one_file 1 "^error: .*optimized.* is required" -- ${TOOL} view ${SAMPLES}/walker.glb)
cli_test(view_no_three 1 "^error: three.js not found: /nonexistent/build/three.min.js is missing" --absent ${WORK}/vt.view -- ${TOOL} view ${SAMPLES}/walker.glb ${SAMPLES}/walker.glb --three /nonexistent -o ${WORK}/vt.view)
cli_test(view_no_three_env 1 "^error: three.js not found: /nonexistent/build/three.min.js" --absent ${WORK}/vt.view -- env ANIMOPT_THREE_DIR=/nonexistent ${TOOL} view ${SAMPLES}/walker.glb ${SAMPLES}/walker.glb -o ${WORK}/vt.view)
cli_test(view_out_not_folder 4 "^error: .*view_not_a_folder: exists and is not a folder" -- ${TOOL} view ${SAMPLES}/walker.glb ${SAMPLES}/walker.glb -o ${WORK}/view_not_a_folder)
