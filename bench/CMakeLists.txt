# Google Benchmark suite (libbenchmark-dev). Built when the package is found.
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "animopt: Google Benchmark not found; bench/ skipped")
  return()
endif()
add_executable(animopt_bench simplify_bench.cpp)
target_link_libraries(animopt_bench PRIVATE animopt::animopt benchmark::benchmark benchmark::benchmark_main)
target_compile_options(animopt_bench PRIVATE ${ANIMOPT_WARNINGS})
