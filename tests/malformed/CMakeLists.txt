# The malformed-input suite: a program writes every hand-made case (and a manifest
# of the exact expected outcomes); a script runs `animopt optimize` on each.
add_executable(malformed_maker make_malformed.cpp)
target_link_libraries(malformed_maker PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(malformed_maker PRIVATE ${ANIMOPT_WARNINGS})

add_test(NAME malformed.suite
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_malformed.sh $<TARGET_FILE:animopt_cli> $<TARGET_FILE:malformed_maker>
          ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(malformed.suite PROPERTIES TIMEOUT 600)
