find_package(GTest REQUIRED)
include(GoogleTest)

set(ANIMOPT_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Shared test data (skipped when absent)")
set(ANIMOPT_SAMPLES_DIR "${PROJECT_SOURCE_DIR}/samples")

file(GLOB ANIMOPT_CORE_TESTS CONFIGURE_DEPENDS core/*_test.cpp)
add_executable(animopt_core_tests ${ANIMOPT_CORE_TESTS})
target_link_libraries(animopt_core_tests PRIVATE animopt::animopt GTest::gtest_main)
target_include_directories(animopt_core_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)  # internal headers (core/fast_math.h)
target_compile_options(animopt_core_tests PRIVATE ${ANIMOPT_WARNINGS})
gtest_discover_tests(animopt_core_tests DISCOVERY_TIMEOUT 60)

file(GLOB ANIMOPT_GLTF_TESTS CONFIGURE_DEPENDS gltf/*_test.cpp)
if(ANIMOPT_GLTF_TESTS)
  add_executable(animopt_gltf_tests ${ANIMOPT_GLTF_TESTS})
  target_link_libraries(animopt_gltf_tests PRIVATE animopt::animopt GTest::gtest_main nlohmann_json::nlohmann_json)
  target_include_directories(animopt_gltf_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(animopt_gltf_tests PRIVATE ${ANIMOPT_WARNINGS})
  target_compile_definitions(animopt_gltf_tests PRIVATE
    ANIMOPT_SHARED_DATA_DIR="${ANIMOPT_SHARED_DATA_DIR}"
    ANIMOPT_SAMPLES_DIR="${ANIMOPT_SAMPLES_DIR}"
    ANIMOPT_TOOL="$<TARGET_FILE:animopt_cli>"
    ANIMOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(animopt_gltf_tests DISCOVERY_TIMEOUT 60)
endif()

file(GLOB ANIMOPT_PIPELINE_TESTS CONFIGURE_DEPENDS pipeline/*_test.cpp)
# bench/mocap.cpp: the generated inputs of the benchmarks (many_animations_test makes the clips).
add_executable(animopt_pipeline_tests ${ANIMOPT_PIPELINE_TESTS} ${PROJECT_SOURCE_DIR}/bench/mocap.cpp)
target_link_libraries(animopt_pipeline_tests PRIVATE animopt::animopt GTest::gtest_main nlohmann_json::nlohmann_json
                      meshoptimizer::meshoptimizer)
target_include_directories(animopt_pipeline_tests PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/bench)
target_compile_options(animopt_pipeline_tests PRIVATE ${ANIMOPT_WARNINGS})
target_compile_definitions(animopt_pipeline_tests PRIVATE
  ANIMOPT_SHARED_DATA_DIR="${ANIMOPT_SHARED_DATA_DIR}"
  ANIMOPT_SAMPLES_DIR="${ANIMOPT_SAMPLES_DIR}"
  ANIMOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(animopt_pipeline_tests DISCOVERY_TIMEOUT 60)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
  add_subdirectory(cli)
endif()
add_subdirectory(malformed)
# The layer rules (core -> gltf -> pipeline) fail a compile where broken.
add_subdirectory(layers)
# The install, its users, the .deb, depfiles and reproducible outputs.
add_subdirectory(package)
