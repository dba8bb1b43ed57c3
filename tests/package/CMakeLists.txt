# Packaging (issue 25), label "package": the install, the CMake and pkg-config
# consumers, the man page, animopt_optimize_assets with Ninja and the .deb, each from
# this build tree, and the shared library built apart (package_test.sh says what each
# asserts); and the depfiles and reproducible outputs of the tool itself.
set(TOOL $<TARGET_FILE:animopt_cli>)
set(WORK ${CMAKE_CURRENT_BINARY_DIR}/work)
file(MAKE_DIRECTORY ${WORK})
# The sanitizer build skips the steps that build other projects (a second consumer
# build there would only double the time; what they check does not depend on it).
set(package_env "")
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  set(package_env ANIMOPT_PACKAGE_TESTS=skip)
endif()
foreach(step install cmake pkgconfig man assets deb)
  add_test(NAME package.${step}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh ${step} ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${WORK})
  set_tests_properties(package.${step} PROPERTIES LABELS package SKIP_RETURN_CODE 77 TIMEOUT 300
                       ENVIRONMENT "${package_env}")
endforeach()
set_tests_properties(package.install PROPERTIES FIXTURES_SETUP animopt_prefix)
set_tests_properties(package.cmake package.pkgconfig package.assets PROPERTIES FIXTURES_REQUIRED animopt_prefix)
# cpack installs into build/_CPack_Packages, the install step into WORK/prefix: the
# two do not share files, but both read the whole build tree; one after the other.
set_tests_properties(package.deb PROPERTIES RESOURCE_LOCK animopt_install)
set_tests_properties(package.install PROPERTIES RESOURCE_LOCK animopt_install)
# The shared library: a second configure and build of the library alone, in WORK/shared
# (its own folders: no lock; it reads the source tree only). Its two compile jobs are
# counted (PROCESSORS), so ctest -j2 runs nothing beside it.
add_test(NAME package.shared
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh shared ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${WORK})
set_tests_properties(package.shared PROPERTIES LABELS package SKIP_RETURN_CODE 77 TIMEOUT 1200 PROCESSORS 2
                     ENVIRONMENT "${package_env}")

add_test(NAME package.depfile COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/depfile_test.sh ${TOOL} ${PROJECT_SOURCE_DIR}/samples ${WORK})
add_test(NAME package.reproducible
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/reproducible_test.sh ${TOOL} ${PROJECT_SOURCE_DIR}/samples ${WORK})
set_tests_properties(package.depfile package.reproducible PROPERTIES LABELS package TIMEOUT 300)
# Once (in a full -j2 run, next to package.deb) reproducible failed in 0.03 s with no
# output kept; not seen again in 6 runs. Not next to the install steps, and the tool's
# message is kept where an input cannot be made.
set_tests_properties(package.depfile package.reproducible PROPERTIES RESOURCE_LOCK animopt_install)
