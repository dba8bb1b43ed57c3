# Makes the man page animopt.1 from the tool's help (cmake -P, run by the build), and
# animopt.1.gz beside it (gzip -n -9: no file name or time stored, reproducible):
#   cmake -DTOOL_DIR=DIR -DHELP2MAN=PATH -DGZIP=PATH -DOUT=animopt.1 -DVERSION=X.Y.Z -P man.cmake
# help2man writes NAME, SYNOPSIS, DESCRIPTION and OPTIONS from `animopt --help`; the
# section COMMANDS holds every subcommand's `animopt COMMAND --help` as it prints it
# (tests/package/man_test.sh checks that every command and option is there). The tool
# runs by name from TOOL_DIR, so the page shows "animopt", not a build path. The
# date is help2man's: SOURCE_DATE_EPOCH when set (reproducible builds), else today.
set(ENV{PATH} "${TOOL_DIR}:$ENV{PATH}")
set(ENV{ASAN_OPTIONS} "detect_leaks=0")  # a sanitizer build's tool prints its help all the same
execute_process(COMMAND animopt --help OUTPUT_VARIABLE help RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "animopt --help failed: ${rc}")
endif()
string(REGEX REPLACE ".*\nSubcommands:\n" "" commands_text "${help}")
string(REGEX MATCHALL "(^|\n)  [a-z]+ " commands "${commands_text}")
set(include_text "[COMMANDS]\nEach command prints its own help with \\fBanimopt\\fR \\fICOMMAND\\fR \\fB\\-\\-help\\fR:\n")
foreach(command ${commands})
  string(STRIP "${command}" command)
  execute_process(COMMAND animopt ${command} --help OUTPUT_VARIABLE text RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "animopt ${command} --help failed: ${rc}")
  endif()
  # roff: backslashes as \e, a leading '.' or "'" made plain text with \&, '-' as \-.
  string(REPLACE "\\" "\\e" text "${text}")
  string(REPLACE "-" "\\-" text "${text}")
  string(REGEX REPLACE "(^|\n)([.'])" "\\1\\\\&\\2" text "${text}")
  string(APPEND include_text ".SS ${command}\n.nf\n${text}.fi\n")
endforeach()
string(APPEND include_text "[SEE ALSO]\nThe README and docs/ of the source: the bound, the report schemas, the exit codes.\n")
get_filename_component(out_dir "${OUT}" DIRECTORY)
file(WRITE "${out_dir}/animopt-commands.h2m" "${include_text}")
execute_process(
  COMMAND ${HELP2MAN} --no-info --no-discard-stderr --section 1 --source "animopt ${VERSION}"
          --version-string "${VERSION}" --include "${out_dir}/animopt-commands.h2m"
          --name "makes glTF 2.0 animations small without making them look different" --output "${OUT}" animopt
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "help2man failed: ${rc}")
endif()
execute_process(COMMAND ${GZIP} -n -9 -c "${OUT}" OUTPUT_FILE "${OUT}.gz" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "gzip ${OUT} failed: ${rc}")
endif()
