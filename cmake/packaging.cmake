# What `cmake --install` and CPack ship (included by CMakeLists.txt; issue 25):
#   bin/animopt                       the tool (exported as animopt::cli)
#   lib/libanimopt.a                  the library: static by default; with
#                                     BUILD_SHARED_LIBS=ON libanimopt.so.0.1 (SONAME), only
#                                     the API exported (ANIMOPT_API, animopt.map)
#   include/animopt/                  the public headers (no third-party type in them)
#   lib/cmake/animopt/                animoptConfig.cmake, its version file, the exported
#                                     targets and animopt_optimize_assets()
#   lib/pkgconfig/animopt.pc          for pkg-config
#   share/animopt/three/              the three.js files of `view` (the page's own files
#                                     are inside the tool), found beside the executable
#   share/man/man1/animopt.1.gz       the man page, made from --help by help2man (gzip -n -9)
# CPack's DEB generator makes animopt_<version>_amd64.deb of the same files, its
# Depends from dpkg-shlibdeps.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# The library users link: the objects of the three layers in one archive (or shared
# object). In a Release build with GCC's link-time optimization those objects carry
# only GCC's intermediate code, which would make every user's link run the whole
# library's LTO (25 s for the consumer test) and fail with another compiler: the
# archive then holds one relocatable object that LTO has compiled (ld -r,
# -flinker-output=nolto-rel; one partition: GCC 12's default partitioning fails on
# a relocatable link).
set(layer_objects $<TARGET_OBJECTS:animopt_core> $<TARGET_OBJECTS:animopt_gltf> $<TARGET_OBJECTS:animopt_pipeline>)
if(NOT BUILD_SHARED_LIBS AND ANIMOPT_IPO AND CMAKE_BUILD_TYPE STREQUAL "Release" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(prelinked ${CMAKE_CURRENT_BINARY_DIR}/generated/animopt_library.o)
  separate_arguments(release_flags UNIX_COMMAND "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_RELEASE}")
  add_custom_command(OUTPUT ${prelinked}
    COMMAND ${CMAKE_CXX_COMPILER} ${release_flags} -fPIC -r -flto=auto -flto-partition=one -flinker-output=nolto-rel
            -o ${prelinked} ${layer_objects}
    DEPENDS animopt_core animopt_gltf animopt_pipeline
    COMMENT "Compiling the installed library's link-time optimized object"
    COMMAND_EXPAND_LISTS VERBATIM)
  add_library(animopt_library STATIC ${prelinked})
  set_source_files_properties(${prelinked} PROPERTIES EXTERNAL_OBJECT ON GENERATED ON)
else()
  add_library(animopt_library ${layer_objects})
endif()
set_target_properties(animopt_library PROPERTIES OUTPUT_NAME animopt EXPORT_NAME animopt LINKER_LANGUAGE CXX
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(animopt_library PUBLIC $<BUILD_INTERFACE:${ANIMOPT_INCLUDE}>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(animopt_library PUBLIC cxx_std_17)
target_link_libraries(animopt_library PUBLIC Threads::Threads PRIVATE meshoptimizer::meshoptimizer draco::draco_static)
if(BUILD_SHARED_LIBS)
  # Its users see the API's declarations with default visibility too (export.h).
  target_compile_definitions(animopt_library INTERFACE ANIMOPT_SHARED)
  target_link_options(animopt_library PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/cmake/animopt.map
                      -Wl,--no-undefined)
  set_property(TARGET animopt_library APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmake/animopt.map)
endif()
set_target_properties(animopt_cli PROPERTIES EXPORT_NAME cli)

# Two install components: "library" (the library, its headers, the CMake package and
# pkg-config file) and "tool" (the tool, view's three.js, the man page). `cmake
# --install` and the .deb take both; `--component library` installs a library built
# alone (tests/package, step shared). The tool's imported target is in its own file,
# which animoptConfig.cmake reads where it is installed.
install(TARGETS animopt_library EXPORT animoptTargets COMPONENT library
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS animopt_cli EXPORT animoptToolTargets COMPONENT tool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/animopt DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT library
        FILES_MATCHING PATTERN "*.h")

set(ANIMOPT_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/animopt)
install(EXPORT animoptTargets NAMESPACE animopt:: DESTINATION ${ANIMOPT_CMAKE_DIR} COMPONENT library)
install(EXPORT animoptToolTargets NAMESPACE animopt:: DESTINATION ${ANIMOPT_CMAKE_DIR} COMPONENT tool)
configure_package_config_file(cmake/animoptConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/generated/animoptConfig.cmake
                              INSTALL_DESTINATION ${ANIMOPT_CMAKE_DIR})
# 0.x: a new minor version may change the API, so 0.1 accepts 0.1.*, not 0.2.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/generated/animoptConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/animoptConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/generated/animoptConfigVersion.cmake cmake/animoptAssets.cmake
        DESTINATION ${ANIMOPT_CMAKE_DIR} COMPONENT library)

# pkg-config: relocatable (the prefix from the .pc file's own folder), so an unpacked
# .deb or a copied prefix works as installed. A static library's users link its
# dependencies themselves, so they are in Libs (Draco's static archive: Debian's
# libdraco.so embeds another tinygltf).
file(RELATIVE_PATH ANIMOPT_PC_TO_PREFIX /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
string(REGEX REPLACE "/$" "" ANIMOPT_PC_TO_PREFIX "${ANIMOPT_PC_TO_PREFIX}")
set(pc_deps "$<TARGET_LINKER_FILE:draco::draco_static> -lmeshoptimizer -pthread")
if(BUILD_SHARED_LIBS)
  set(ANIMOPT_PC_CFLAGS " -DANIMOPT_SHARED")
  set(ANIMOPT_PC_LIBS "")
  set(ANIMOPT_PC_LIBS_PRIVATE "${pc_deps}")
else()
  set(ANIMOPT_PC_CFLAGS "")
  set(ANIMOPT_PC_LIBS "${pc_deps}")
  set(ANIMOPT_PC_LIBS_PRIVATE "")
endif()
configure_file(cmake/animopt.pc.in ${CMAKE_CURRENT_BINARY_DIR}/generated/animopt.pc.in @ONLY)
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/animopt.pc
     INPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/animopt.pc.in)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/animopt.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig
        COMPONENT library)

# view's three.js files, in the npm package's layout (animopt::defaultThreeDir finds
# them at ../share/animopt/three from the executable). Skipped with a warning where
# scripts/setup could not install three.
set(three_source ${CMAKE_CURRENT_SOURCE_DIR}/tools/viewer/node_modules/three)
set(ANIMOPT_THREE_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/animopt/three)
foreach(file build/three.min.js examples/js/loaders/GLTFLoader.js examples/js/controls/OrbitControls.js LICENSE
             examples/js/libs/draco/gltf/draco_decoder.js examples/js/libs/draco/README.md)
  if(NOT EXISTS ${three_source}/${file})
    message(WARNING "animopt: ${three_source}/${file} is missing (scripts/setup): `view` of an installed tool will "
                    "not find three.js")
    continue()
  endif()
  get_filename_component(folder ${file} DIRECTORY)
  install(FILES ${three_source}/${file} DESTINATION ${ANIMOPT_THREE_INSTALL_DIR}/${folder} COMPONENT tool)
endforeach()

# The man page, from --help (help2man: scripts/setup installs it), installed gzipped
# as Debian's policy asks (gzip -n -9: no name or time in the header, so the same
# page gives the same bytes); build/animopt.1 stays for reading and the tests.
find_program(ANIMOPT_HELP2MAN help2man)
find_program(ANIMOPT_GZIP gzip)
if(ANIMOPT_HELP2MAN AND ANIMOPT_GZIP)
  set(man_page ${CMAKE_CURRENT_BINARY_DIR}/animopt.1)
  add_custom_command(OUTPUT ${man_page} ${man_page}.gz
    COMMAND ${CMAKE_COMMAND} -DTOOL_DIR=$<TARGET_FILE_DIR:animopt_cli> -DHELP2MAN=${ANIMOPT_HELP2MAN}
            -DGZIP=${ANIMOPT_GZIP} -DOUT=${man_page} -DVERSION=${PROJECT_VERSION}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/man.cmake
    DEPENDS animopt_cli ${CMAKE_CURRENT_SOURCE_DIR}/cmake/man.cmake
    COMMENT "Making the man page animopt.1 (and animopt.1.gz) from --help" VERBATIM)
  add_custom_target(animopt_man ALL DEPENDS ${man_page} ${man_page}.gz)
  install(FILES ${man_page}.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT tool)
else()
  message(WARNING "animopt: help2man or gzip not found (scripts/setup installs help2man): no man page")
endif()

# The Debian package: `cpack -G DEB` in the build folder.
set(CPACK_PACKAGE_NAME animopt)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "animopt developers <animopt@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "makes glTF 2.0 animations small without making them look different")
string(CONCAT CPACK_PACKAGE_DESCRIPTION
  "animopt optimizes the animations of glTF 2.0 files within a world-space error bound, verified by forward "
  "kinematics. The package holds the animopt tool, its man page, the C++ library (libanimopt, its headers, "
  "CMake package and pkg-config file) and animopt_optimize_assets() for CMake builds.")
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# The library's users also link Draco and meshoptimizer (and find them with CMake).
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libdraco-dev, libmeshoptimizer-dev")
include(CPack)
