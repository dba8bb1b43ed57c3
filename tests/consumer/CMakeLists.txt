# A user of the installed library (tests/package, step cmake):
#   cmake -S tests/consumer -B build -DCMAKE_PREFIX_PATH=PREFIX
cmake_minimum_required(VERSION 3.16)
project(animopt_consumer LANGUAGES CXX)
find_package(animopt 0.1 REQUIRED)
message(STATUS "animopt ${animopt_VERSION} found in ${animopt_DIR}")
add_executable(animopt_consumer main.cpp)
target_link_libraries(animopt_consumer PRIVATE animopt::animopt)
