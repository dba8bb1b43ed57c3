# animopt_optimize_assets(TARGET name SOURCES file... OUTPUT_DIR dir [OPTIONS arg...])
#
# One custom command per asset: `animopt optimize SOURCE -o OUTPUT_DIR/NAME --depfile
# OUTPUT_DIR/NAME.d OPTIONS...`, and a target `name` (built by default) that depends
# on all the outputs. The depfile names every file the run read (the .gltf, its .bin
# files, its images), so the generator (Ninja; Makefiles from CMake 3.20 on) runs
# again only the assets whose inputs changed, in parallel, and nothing when nothing
# did. SOURCES relative to the current source folder, OUTPUT_DIR to the current
# binary folder; each output keeps its source's file name (.gltf or .glb). The tool
# is animopt::cli (installed with the library), or ANIMOPT_EXECUTABLE when set.
function(animopt_optimize_assets)
  cmake_parse_arguments(PARSE_ARGV 0 arg "" "TARGET;OUTPUT_DIR" "SOURCES;OPTIONS")
  if(NOT arg_TARGET OR NOT arg_SOURCES OR NOT arg_OUTPUT_DIR)
    message(FATAL_ERROR "animopt_optimize_assets: TARGET, SOURCES and OUTPUT_DIR are required")
  endif()
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "animopt_optimize_assets: unknown arguments: ${arg_UNPARSED_ARGUMENTS}")
  endif()
  if(ANIMOPT_EXECUTABLE)
    set(tool ${ANIMOPT_EXECUTABLE})
  elseif(NOT TARGET animopt::cli)
    message(FATAL_ERROR "animopt_optimize_assets: the tool is not installed (animopt::cli); set ANIMOPT_EXECUTABLE")
  else()
    set(tool $<TARGET_FILE:animopt::cli>)
  endif()
  get_filename_component(out_dir "${arg_OUTPUT_DIR}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_BINARY_DIR}")
  file(MAKE_DIRECTORY "${out_dir}")
  set(outputs)
  foreach(source IN LISTS arg_SOURCES)
    get_filename_component(input "${source}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    get_filename_component(name "${input}" NAME)
    set(output "${out_dir}/${name}")
    if(output IN_LIST outputs)
      message(FATAL_ERROR "animopt_optimize_assets: two sources would be written to ${output}")
    endif()
    add_custom_command(
      OUTPUT "${output}"
      COMMAND "${tool}" optimize "${input}" -o "${output}" --depfile "${output}.d" -q ${arg_OPTIONS}
      DEPENDS "${input}" "${tool}"
      DEPFILE "${output}.d"
      COMMENT "animopt: optimizing ${source}"
      VERBATIM)
    list(APPEND outputs "${output}")
  endforeach()
  add_custom_target(${arg_TARGET} ALL DEPENDS ${outputs})
endfunction()
