# The layer rules of ../../CMakeLists.txt, shown to fail a build. Each probe is a tiny
# source compiled (never linked; not part of `all`) with the include folders of one
# layer: its own target's, and what the layers below it export. A test builds it
# with `cmake --build` and matches the compiler's answer: the probes that include
# what their layer may not see must fail with "No such file" (a header of a higher
# layer, another layer's private header) or with the forbid tree's #error (a glTF or
# JSON library), and each layer's positive probe, which includes everything that
# layer may see, must compile (so a failing probe fails for its include alone).

# The layers each layer links (what it sees of them: their public include folders).
set(layers_below_core "")
set(layers_below_gltf core)
set(layers_below_pipeline gltf core)

# layers_probe(NAME LAYER): an object library of NAME.cpp compiled as LAYER: with the
# layer's own include folders and the public ones of the layers below (taken from the
# targets, not linked: a probe builds nothing else).
function(layers_probe name layer)
  add_library(layers_${name} OBJECT EXCLUDE_FROM_ALL ${name}.cpp)
  target_include_directories(layers_${name} PRIVATE $<TARGET_PROPERTY:animopt_${layer},INCLUDE_DIRECTORIES>)
  foreach(below ${layers_below_${layer}})
    target_include_directories(layers_${name} PRIVATE $<TARGET_PROPERTY:animopt_${below},INTERFACE_INCLUDE_DIRECTORIES>)
  endforeach()
  target_compile_options(layers_${name} PRIVATE ${ANIMOPT_WARNINGS})
endfunction()

# layers_test(NAME LAYER [REGEX]): the test layers.NAME; with REGEX, the compile must
# fail with an error matching it; without, it must succeed.
function(layers_test name layer)
  layers_probe(${name} ${layer})
  add_test(NAME layers.${name} COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target layers_${name})
  # One build in the tree at a time.
  set_tests_properties(layers.${name} PROPERTIES RESOURCE_LOCK animopt_build_tree TIMEOUT 300)
  if(ARGC GREATER 2)
    set_tests_properties(layers.${name} PROPERTIES PASS_REGULAR_EXPRESSION "${ARGV2}")
  endif()
endfunction()

set(missing "No such file or directory")
layers_test(core_sees_core core)
layers_test(core_includes_gltf core "animopt/gltf/gltf_io.h: ${missing}")
layers_test(core_includes_pipeline core "animopt/optimize.h: ${missing}")
layers_test(core_includes_json core "#error \"animopt layers: the core layer may not include <nlohmann/json.hpp>")
layers_test(core_includes_tinygltf core "#error \"animopt layers: the core layer may not include <tiny_gltf.h>")
layers_test(core_includes_draco core "#error \"animopt layers: the core layer may not include <draco/compression/decode.h>")
layers_test(gltf_sees_gltf gltf)
layers_test(gltf_includes_pipeline gltf "animopt/keyposes.h: ${missing}")
layers_test(gltf_includes_pipeline_private gltf "pipeline/markup.h: ${missing}")
layers_test(pipeline_sees_pipeline pipeline)
layers_test(pipeline_includes_core_private pipeline "core/curve_math.h: ${missing}")
layers_test(pipeline_includes_gltf_private pipeline "gltf/document_impl.h: ${missing}")
layers_test(pipeline_includes_tinygltf pipeline "#error \"animopt layers: the pipeline layer may not include <tiny_gltf.h>")
layers_test(pipeline_includes_meshopt pipeline "#error \"animopt layers: the pipeline layer may not include <meshoptimizer.h>")
