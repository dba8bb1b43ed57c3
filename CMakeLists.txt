cmake_minimum_required(VERSION 3.16)
project(animopt VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ANIMOPT_BUILD_TESTS "Build the tests" ON)
option(ANIMOPT_BUILD_SAMPLES "Build the sample generator" ON)
option(ANIMOPT_BUILD_BENCH "Build the Google Benchmark suite in bench/ (when found)" ON)

find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(meshoptimizer REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(draco REQUIRED)
find_package(Threads REQUIRED)

set(ANIMOPT_WARNINGS -Wall -Wextra -Wno-unused-parameter -Wno-missing-field-initializers)

# Core: curves, rotations, simplification, error. Only the standard library and GLM.
file(GLOB ANIMOPT_CORE_SOURCES CONFIGURE_DEPENDS src/core/*.cpp)
# glTF I/O: the only place that sees tinygltf, nlohmann-json and file bytes.
file(GLOB ANIMOPT_GLTF_SOURCES CONFIGURE_DEPENDS src/gltf/*.cpp)
file(GLOB ANIMOPT_PIPELINE_SOURCES CONFIGURE_DEPENDS src/pipeline/*.cpp)

add_library(animopt STATIC ${ANIMOPT_CORE_SOURCES} ${ANIMOPT_GLTF_SOURCES} ${ANIMOPT_PIPELINE_SOURCES})
add_library(animopt::animopt ALIAS animopt)
target_include_directories(animopt PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                   PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# The static Draco library: Debian's libdraco.so carries its own tinygltf 2.6.3 and
# exports its symbols (see FIELD-NOTES); ours is compiled hidden in one TU anyway.
target_link_libraries(animopt PRIVATE glm::glm nlohmann_json::nlohmann_json meshoptimizer::meshoptimizer Eigen3::Eigen
                      draco::draco_static)
target_link_libraries(animopt PUBLIC Threads::Threads)
target_compile_options(animopt PRIVATE ${ANIMOPT_WARNINGS})
set_target_properties(animopt PROPERTIES POSITION_INDEPENDENT_CODE ON)
# tinygltf is compiled here, in one translation unit with hidden visibility: Debian's
# libdraco.so embeds an older tinygltf that exports the same symbol names.
set_source_files_properties(src/gltf/tinygltf_impl.cpp PROPERTIES COMPILE_OPTIONS "-fvisibility=hidden;-w")

add_executable(animopt_cli src/cli/main.cpp)
set_target_properties(animopt_cli PROPERTIES OUTPUT_NAME animopt)
target_link_libraries(animopt_cli PRIVATE animopt::animopt CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(animopt_cli PRIVATE ${ANIMOPT_WARNINGS})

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
