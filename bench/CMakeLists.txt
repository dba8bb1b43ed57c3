# The reference input of the performance benchmarks (issue 7): make_mocap OUT.glb.
# The generator itself (mocap.cpp, makeMocapGlb) is compiled into animopt_bench too.
add_executable(make_mocap make_mocap.cpp mocap.cpp)
target_link_libraries(make_mocap PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(make_mocap PRIVATE ${ANIMOPT_WARNINGS})
# The guided search on a long take (quick verifications, then the plan in full): a
# command-line test, here where make_mocap is.
if(ANIMOPT_BUILD_TESTS)
  add_test(NAME cli.long_take COMMAND ${PROJECT_SOURCE_DIR}/tests/cli/long_take.sh $<TARGET_FILE:animopt_cli>
           $<TARGET_FILE:make_mocap> ${CMAKE_CURRENT_BINARY_DIR})
  # The 2,000-clip input of scripts/bench-clips (issue 24), planned and verified per
  # animation; some 15 s in Release, skipped in the sanitizer build (77).
  add_test(NAME cli.many_clips COMMAND ${PROJECT_SOURCE_DIR}/tests/cli/many_clips.sh $<TARGET_FILE:animopt_cli>
           $<TARGET_FILE:make_mocap> ${CMAKE_CURRENT_BINARY_DIR})
  set(many_clips_env "")
  if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
    set(many_clips_env ANIMOPT_MANY_CLIPS=skip)
  endif()
  set_tests_properties(cli.many_clips PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 ENVIRONMENT "${many_clips_env}")
endif()

# Google Benchmark suite (libbenchmark-dev). Built when the package is found.
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "animopt: Google Benchmark not found; bench/ skipped")
  return()
endif()
add_executable(animopt_bench simplify_bench.cpp world_bench.cpp pipeline_bench.cpp mocap.cpp)
target_link_libraries(animopt_bench PRIVATE animopt::animopt nlohmann_json::nlohmann_json benchmark::benchmark
                      benchmark::benchmark_main)
target_compile_options(animopt_bench PRIVATE ${ANIMOPT_WARNINGS})
