# Standalone libFuzzer project for animopt (not part of the top-level build).
#
#   CC=clang CXX=clang++ cmake -S fuzz -B build-fuzz && cmake --build build-fuzz -j2
#
# or simply scripts/fuzz [SECONDS]. It compiles the library sources itself (the same
# globs, include folders, definitions and dependencies as ../CMakeLists.txt) with
# coverage instrumentation and ASan + UBSan, and links one binary per fuzz/*.cpp.
cmake_minimum_required(VERSION 3.16)
project(animopt_fuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  # The optimization level comes from ANIMOPT_FUZZ_FLAGS; no -O2/-DNDEBUG on top.
  set(CMAKE_BUILD_TYPE None CACHE STRING "Build type" FORCE)
endif()

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "fuzz/: libFuzzer needs clang++ (configure with CC=clang CXX=clang++)")
endif()

get_filename_component(ANIMOPT_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)

find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(meshoptimizer REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(draco REQUIRED)

# UBSan findings abort (else they are only printed and libFuzzer never sees them).
set(ANIMOPT_FUZZ_SANITIZE address,undefined)
set(ANIMOPT_FUZZ_FLAGS -g -O1 -fno-omit-frame-pointer -fno-sanitize-recover=undefined)

file(GLOB ANIMOPT_CORE_SOURCES CONFIGURE_DEPENDS ${ANIMOPT_ROOT}/src/core/*.cpp)
file(GLOB ANIMOPT_GLTF_SOURCES CONFIGURE_DEPENDS ${ANIMOPT_ROOT}/src/gltf/*.cpp)
file(GLOB ANIMOPT_PIPELINE_SOURCES CONFIGURE_DEPENDS ${ANIMOPT_ROOT}/src/pipeline/*.cpp)

# The library: instrumented for coverage (fuzzer-no-link: no main), sanitized.
add_library(animopt_fuzzlib STATIC ${ANIMOPT_CORE_SOURCES} ${ANIMOPT_GLTF_SOURCES} ${ANIMOPT_PIPELINE_SOURCES})
target_include_directories(animopt_fuzzlib PUBLIC ${ANIMOPT_ROOT}/include PRIVATE ${ANIMOPT_ROOT}/src)
# Draco as in ../CMakeLists.txt (static: Debian's libdraco.so exports an older tinygltf);
# the library's run (run.cpp: optimizeFile applies Draco) pulls draco.cpp into every
# target that calls the run.
target_link_libraries(animopt_fuzzlib PRIVATE glm::glm nlohmann_json::nlohmann_json meshoptimizer::meshoptimizer
                                              Eigen3::Eigen PUBLIC draco::draco_static)
target_compile_options(animopt_fuzzlib PRIVATE -Wall -Wextra -Wno-unused-parameter -Wno-missing-field-initializers
                                               -fsanitize=fuzzer-no-link,${ANIMOPT_FUZZ_SANITIZE}
                                               ${ANIMOPT_FUZZ_FLAGS})
# As in ../CMakeLists.txt: tinygltf in one translation unit with hidden visibility.
set_source_files_properties(${ANIMOPT_ROOT}/src/gltf/tinygltf_impl.cpp PROPERTIES COMPILE_OPTIONS
                            "-fvisibility=hidden;-w")

file(GLOB ANIMOPT_FUZZ_TARGETS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(source ${ANIMOPT_FUZZ_TARGETS})
  get_filename_component(target ${source} NAME_WE)
  add_executable(${target} ${source})
  target_include_directories(${target} PRIVATE ${ANIMOPT_ROOT}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE animopt_fuzzlib glm::glm nlohmann_json::nlohmann_json
                                          meshoptimizer::meshoptimizer Eigen3::Eigen)
  target_compile_options(${target} PRIVATE -Wall -Wextra -fsanitize=fuzzer,${ANIMOPT_FUZZ_SANITIZE}
                                           ${ANIMOPT_FUZZ_FLAGS})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,${ANIMOPT_FUZZ_SANITIZE})
endforeach()

# The seed-corpus generator (plain build, not a fuzzer): fuzz/make_corpus.sh runs it.
add_executable(make_seed_corpus ${CMAKE_CURRENT_SOURCE_DIR}/tools/make_seed_corpus.cpp)
target_link_libraries(make_seed_corpus PRIVATE nlohmann_json::nlohmann_json meshoptimizer::meshoptimizer)
