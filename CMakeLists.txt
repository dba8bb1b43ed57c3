cmake_minimum_required(VERSION 3.16)
project(animopt VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Link-time optimization in Release builds: the per-key loops call across source
# files (slerp, the error measures), and the verification is some 8% quicker inlined.
include(CheckIPOSupported)
check_ipo_supported(RESULT ANIMOPT_IPO OUTPUT ANIMOPT_IPO_OUTPUT LANGUAGES CXX)
if(ANIMOPT_IPO)
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION_RELEASE ON)
endif()

option(ANIMOPT_BUILD_TESTS "Build the tests" ON)
option(ANIMOPT_BUILD_SAMPLES "Build the sample generator" ON)
option(ANIMOPT_BUILD_BENCH "Build the Google Benchmark suite in bench/ (when found)" ON)
option(BUILD_SHARED_LIBS "The installed library libanimopt as a shared library (default: static)" OFF)

# One version: the project's, which animopt::kVersion (include/animopt/version.h) repeats.
file(STRINGS include/animopt/version.h version_line REGEX "kVersion = ")
if(NOT version_line MATCHES "\"${PROJECT_VERSION}\"")
  message(FATAL_ERROR "include/animopt/version.h (${version_line}) differs from the project version ${PROJECT_VERSION}")
endif()

find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(meshoptimizer REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(draco REQUIRED)
find_package(Threads REQUIRED)

set(ANIMOPT_WARNINGS -Wall -Wextra -Wno-unused-parameter -Wno-missing-field-initializers)

# Three libraries, each seeing only its own layer and those below it:
#
#   animopt_core      src/core, the core public headers (ANIMOPT_CORE_HEADERS): curves,
#                     rotations, sampling, simplification, world error, Status. The
#                     standard library and Threads only: no glTF, no JSON.
#   animopt_gltf      src/gltf, include/animopt/gltf/: the only layer that sees tinygltf,
#                     Draco and meshoptimizer, and that parses or writes glTF bytes.
#   animopt_pipeline  src/pipeline, every other include/animopt/*.h: the optimizer, key
#                     poses, compare, sweep, reports and views, on core and gltf.
#   animopt           (animopt::animopt) all three, for the CLI, tests, bench and fuzz.
#
# nlohmann-json is a PRIVATE dependency of gltf (tinygltf's JSON, the document's
# extras) and of pipeline (the writers of the JSON reports: animopt-report,
# animopt-keyposes, compare, sweep and the view manifest). Those reports are the
# pipeline's own outputs, made from its own result structs; moving them into gltf
# would make the file-format layer depend on the pipeline's reports (the layers
# upside down) or add a JSON-writing API to gltf that only wraps nlohmann. No public
# header names a nlohmann type, so nothing above pipeline sees it through a header;
# the core stays JSON-free.
#
# All public headers share the include/animopt/ root, so include paths alone would not
# separate the layers: configure makes one tree of symbolic links a layer
# (build/layers/<layer>/animopt/..., and build/layers/<layer>-private/<layer>/ for its
# src/<layer>/*.h), and each target gets its own trees and, through its links, those of
# the layers below. A header of a higher layer, or another layer's private header, is
# then "No such file". The libraries a layer may not use sit in /usr/include, which
# every compile sees; a layer's "forbid" tree holds headers of the same names whose
# only line is an #error, found before the system's. tests/layers/ shows both rules fail
# a compile (and that the same probes compile with the allowed headers).
set(ANIMOPT_LAYERS_DIR ${CMAKE_CURRENT_BINARY_DIR}/layers)
set(ANIMOPT_CORE_HEADERS curve.h error.h export.h parallel.h rotation.h sample.h simplify.h split.h status.h
                         version.h world.h)
list(TRANSFORM ANIMOPT_CORE_HEADERS PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/include/animopt/)
file(GLOB_RECURSE ANIMOPT_GLTF_HEADERS CONFIGURE_DEPENDS include/animopt/gltf/*.h)
# Every other public header is the pipeline's (new ones are picked up on configure).
file(GLOB ANIMOPT_PIPELINE_HEADERS CONFIGURE_DEPENDS include/animopt/*.h)
list(REMOVE_ITEM ANIMOPT_PIPELINE_HEADERS ${ANIMOPT_CORE_HEADERS})

# animopt_layer_tree(TREE ROOT FILE...): links build/layers/TREE/<FILE relative to ROOT>
# to FILE, the tree made again (a header that moved layers leaves no stale link).
function(animopt_layer_tree tree root)
  file(REMOVE_RECURSE ${ANIMOPT_LAYERS_DIR}/${tree})
  foreach(file ${ARGN})
    file(RELATIVE_PATH relative ${root} ${file})
    get_filename_component(folder ${ANIMOPT_LAYERS_DIR}/${tree}/${relative} DIRECTORY)
    file(MAKE_DIRECTORY ${folder})
    file(CREATE_LINK ${file} ${ANIMOPT_LAYERS_DIR}/${tree}/${relative} SYMBOLIC)
  endforeach()
endfunction()
# animopt_forbid_tree(TREE LAYER ROOT FILE...): build/layers/TREE/<FILE relative to
# ROOT>, each an #error naming the layer and the header (the trees are made again on
# each configure, below).
function(animopt_forbid_tree tree layer root)
  foreach(file ${ARGN})
    file(RELATIVE_PATH relative ${root} ${file})
    file(WRITE ${ANIMOPT_LAYERS_DIR}/${tree}/${relative}
         "#error \"animopt layers: the ${layer} layer may not include <${relative}> (the layer rules: CMakeLists.txt)\"\n")
  endforeach()
endfunction()

set(ANIMOPT_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include)
animopt_layer_tree(core ${ANIMOPT_INCLUDE} ${ANIMOPT_CORE_HEADERS})
animopt_layer_tree(gltf ${ANIMOPT_INCLUDE} ${ANIMOPT_GLTF_HEADERS})
animopt_layer_tree(pipeline ${ANIMOPT_INCLUDE} ${ANIMOPT_PIPELINE_HEADERS})
foreach(layer core gltf pipeline)
  file(GLOB private_headers CONFIGURE_DEPENDS src/${layer}/*.h)
  animopt_layer_tree(${layer}-private ${CMAKE_CURRENT_SOURCE_DIR}/src ${private_headers})
endforeach()

# The headers of the glTF libraries (tinygltf, Draco, meshoptimizer) and of JSON.
find_path(ANIMOPT_TINYGLTF_INCLUDE tiny_gltf.h REQUIRED)
find_path(ANIMOPT_MESHOPT_INCLUDE meshoptimizer.h REQUIRED)
find_path(ANIMOPT_DRACO_INCLUDE draco/compression/decode.h REQUIRED)
find_path(ANIMOPT_JSON_INCLUDE nlohmann/json.hpp REQUIRED)
file(GLOB_RECURSE draco_headers ${ANIMOPT_DRACO_INCLUDE}/draco/*.h)
file(GLOB json_headers ${ANIMOPT_JSON_INCLUDE}/nlohmann/*.hpp)
file(REMOVE_RECURSE ${ANIMOPT_LAYERS_DIR}/core-forbid ${ANIMOPT_LAYERS_DIR}/pipeline-forbid)
foreach(layer core pipeline)
  animopt_forbid_tree(${layer}-forbid ${layer} ${ANIMOPT_TINYGLTF_INCLUDE} ${ANIMOPT_TINYGLTF_INCLUDE}/tiny_gltf.h)
  animopt_forbid_tree(${layer}-forbid ${layer} ${ANIMOPT_MESHOPT_INCLUDE} ${ANIMOPT_MESHOPT_INCLUDE}/meshoptimizer.h)
  animopt_forbid_tree(${layer}-forbid ${layer} ${ANIMOPT_DRACO_INCLUDE} ${draco_headers})
endforeach()
animopt_forbid_tree(core-forbid core ${ANIMOPT_JSON_INCLUDE} ${json_headers})

# animopt_layer(NAME SOURCES...): a static library of one layer with its trees.
function(animopt_layer name)
  add_library(animopt_${name} STATIC ${ARGN})
  add_library(animopt::${name} ALIAS animopt_${name})
  target_include_directories(animopt_${name}
    PUBLIC $<BUILD_INTERFACE:${ANIMOPT_LAYERS_DIR}/${name}>
    PRIVATE ${ANIMOPT_LAYERS_DIR}/${name}-private)
  if(EXISTS ${ANIMOPT_LAYERS_DIR}/${name}-forbid)
    target_include_directories(animopt_${name} BEFORE PRIVATE ${ANIMOPT_LAYERS_DIR}/${name}-forbid)
  endif()
  target_compile_options(animopt_${name} PRIVATE ${ANIMOPT_WARNINGS})
  set_target_properties(animopt_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  # The shared libanimopt is made of these objects: only what ANIMOPT_API marks
  # (include/animopt/export.h) is exported. The static build compiles them as before.
  if(BUILD_SHARED_LIBS)
    target_compile_definitions(animopt_${name} PRIVATE ANIMOPT_SHARED)
    target_compile_options(animopt_${name} PRIVATE -fvisibility=hidden -fvisibility-inlines-hidden)
  endif()
endfunction()

file(GLOB ANIMOPT_CORE_SOURCES CONFIGURE_DEPENDS src/core/*.cpp)
file(GLOB ANIMOPT_GLTF_SOURCES CONFIGURE_DEPENDS src/gltf/*.cpp)
file(GLOB ANIMOPT_PIPELINE_SOURCES CONFIGURE_DEPENDS src/pipeline/*.cpp)

animopt_layer(core ${ANIMOPT_CORE_SOURCES})
target_link_libraries(animopt_core PUBLIC Threads::Threads)

animopt_layer(gltf ${ANIMOPT_GLTF_SOURCES})
# The static Draco library: Debian's libdraco.so carries its own tinygltf 2.6.3 and
# exports its symbols (see FIELD-NOTES); ours is compiled hidden in one TU anyway.
target_link_libraries(animopt_gltf PUBLIC animopt_core
                      PRIVATE nlohmann_json::nlohmann_json meshoptimizer::meshoptimizer draco::draco_static)
# tinygltf is compiled here, in one translation unit with hidden visibility: Debian's
# libdraco.so embeds an older tinygltf that exports the same symbol names.
set_source_files_properties(src/gltf/tinygltf_impl.cpp PROPERTIES COMPILE_OPTIONS "-fvisibility=hidden;-w")

animopt_layer(pipeline ${ANIMOPT_PIPELINE_SOURCES})
target_link_libraries(animopt_pipeline PUBLIC animopt_gltf animopt_core
                      PRIVATE nlohmann_json::nlohmann_json Eigen3::Eigen)

add_library(animopt INTERFACE)
add_library(animopt::animopt ALIAS animopt)
target_link_libraries(animopt INTERFACE animopt_pipeline animopt_gltf animopt_core)

# The page of `animopt view`: src/pipeline/viewer/ becomes byte arrays in a generated
# source (CMake runs again when one of those files changes).
function(animopt_embed_viewer file symbol out_var)
  set(path ${CMAKE_CURRENT_SOURCE_DIR}/src/pipeline/viewer/${file})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${path})
  file(READ ${path} hex HEX)
  string(LENGTH "${hex}" digits)
  math(EXPR size "${digits} / 2")
  string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
  set(${out_var} "${${out_var}}extern const unsigned char ${symbol}[] = {${bytes}0};\nextern const size_t ${symbol}Size = ${size};\n" PARENT_SCOPE)
endfunction()
set(viewer_source "// Generated by CMakeLists.txt from src/pipeline/viewer/: do not edit.\n#include <cstddef>\nnamespace animopt::detail {\n")
animopt_embed_viewer(index.html kViewerIndexHtml viewer_source)
animopt_embed_viewer(viewer.js kViewerJs viewer_source)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/generated/viewer_files.cpp.tmp "${viewer_source}}  // namespace animopt::detail\n")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/generated/viewer_files.cpp.tmp ${CMAKE_CURRENT_BINARY_DIR}/generated/viewer_files.cpp COPYONLY)
target_sources(animopt_pipeline PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated/viewer_files.cpp)

add_executable(animopt_cli src/cli/main.cpp src/cli/depfile.cpp)
set_target_properties(animopt_cli PROPERTIES OUTPUT_NAME animopt)
target_link_libraries(animopt_cli PRIVATE animopt::animopt CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(animopt_cli PRIVATE ${ANIMOPT_WARNINGS})
# Where view's three.js is found (animopt::defaultThreeDir): relative to the running
# executable's folder, ../share/animopt/three installed; in the build tree,
# share/animopt/three beside the tool, a link to the source tree's copy (scripts/setup).
# No absolute path is compiled in, so the installed files do not depend on this tree.
include(GNUInstallDirs)
file(RELATIVE_PATH three_relative /${CMAKE_INSTALL_BINDIR} /${CMAKE_INSTALL_DATADIR}/animopt/three)
set_source_files_properties(src/pipeline/view.cpp PROPERTIES COMPILE_DEFINITIONS "ANIMOPT_THREE_RELATIVE=\"${three_relative}\"")
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/share/animopt)
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/tools/viewer/node_modules/three ${CMAKE_CURRENT_BINARY_DIR}/share/animopt/three
     SYMBOLIC)

# Install rules, the package config, pkg-config, the man page and the .deb.
include(cmake/packaging.cmake)

if(ANIMOPT_BUILD_SAMPLES)
  add_executable(make_samples samples/make_samples.cpp)
  target_link_libraries(make_samples PRIVATE nlohmann_json::nlohmann_json glm::glm)
endif()

if(ANIMOPT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(ANIMOPT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
