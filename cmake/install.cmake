# Install rules, the CMake package, pkg-config and the Debian packages (CPack). Included by
# the top-level CMakeLists.txt when MODE13_INSTALL is on. Nothing installed names a path of
# the build machine: the package config finds itself and its dependencies from where it
# lies, the executable finds DATADIR/mode13 from where it lies.
#
# Two components, as Debian splits a library: `runtime` (the mode13 package: the
# executable, the run-time files of share/mode13, the docs) and `dev` (mode13-dev: the
# static libraries, headers, CMake package, mode13.pc and the examples, depending on mode13
# and on the -dev packages of what the libraries link).
include(CMakePackageConfigHelpers)

set(MODE13_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/mode13)
set(MODE13_DATA_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/mode13)
set(MODE13_DEV_DOC_DIR ${CMAKE_INSTALL_DATADIR}/doc/mode13-dev)

list(TRANSFORM mode13_exported PREPEND mode13_ OUTPUT_VARIABLE mode13_exported_targets)
install(TARGETS ${mode13_exported_targets} EXPORT mode13Targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
if(TARGET mode13)
  install(TARGETS mode13 RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
endif()

# Public headers; the platform ones only with the platform layer.
set(mode13_header_excludes)
if(NOT MODE13_BUILD_PLATFORM)
  set(mode13_header_excludes PATTERN present.hpp EXCLUDE PATTERN platform EXCLUDE
                              PATTERN music.hpp EXCLUDE PATTERN video.hpp EXCLUDE)
endif()
install(DIRECTORY include/mode13 DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev
        FILES_MATCHING PATTERN *.hpp ${mode13_header_excludes})
install(FILES ${MODE13_GENERATED_INCLUDE}/mode13/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mode13 COMPONENT dev)

# Run-time files: meshes, palettes, scene files, the example music.
foreach(f IN LISTS mode13_data)
  get_filename_component(dir ${f} DIRECTORY)
  install(FILES assets/${f} DESTINATION ${MODE13_DATA_INSTALL_DIR}/${dir} COMPONENT runtime)
endforeach()
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT runtime)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs COMPONENT runtime
        FILES_MATCHING PATTERN "*.md" PATTERN "*.png" PATTERN "*.gif")
# The examples, with a CMakeLists.txt that builds them against the installed package.
install(DIRECTORY examples/ DESTINATION ${MODE13_DEV_DOC_DIR}/examples COMPONENT dev
        FILES_MATCHING PATTERN "*.cpp" PATTERN "CMakeLists.txt")

# The CMake package: mode13Config.cmake (finds the dependencies, names the data folder),
# its version file, and the exported targets mode13::core, ::load, ::io, ::reference,
# ::platform, ::music, ::video.
install(EXPORT mode13Targets NAMESPACE mode13:: FILE mode13Targets.cmake
        DESTINATION ${MODE13_CMAKE_DIR} COMPONENT dev)
configure_package_config_file(cmake/mode13Config.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/mode13Config.cmake INSTALL_DESTINATION ${MODE13_CMAKE_DIR}
  PATH_VARS MODE13_DATA_INSTALL_DIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/mode13ConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mode13Config.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/mode13ConfigVersion.cmake
        DESTINATION ${MODE13_CMAKE_DIR} COMPONENT dev)

# mode13.pc from the same variables. The libraries are static, so their dependencies go in
# Requires and Libs (not .private): `pkg-config --libs mode13` links a program as it is.
set(MODE13_PC_LIBS "-lmode13_io -lmode13_reference -lmode13_load -lmode13_core")
set(MODE13_PC_REQUIRES "libpng16, tomlplusplus")
if(MODE13_BUILD_PLATFORM)
  set(MODE13_PC_LIBS "-lmode13_platform -lmode13_video -lmode13_music ${MODE13_PC_LIBS}")
  string(APPEND MODE13_PC_REQUIRES ", glfw3, libgif, libopenmpt")
  set(MODE13_PC_EXTRA_LIBS "${CMAKE_DL_LIBS}")
  if(MODE13_PC_EXTRA_LIBS)
    set(MODE13_PC_EXTRA_LIBS "-l${MODE13_PC_EXTRA_LIBS}")
  endif()
endif()
# The prefix as seen from the .pc file's own folder, so that the file works wherever the
# tree is installed (cmake --install --prefix, the .deb, dpkg -x into a scratch root).
file(RELATIVE_PATH MODE13_PC_TO_PREFIX ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
string(REGEX REPLACE "/$" "" MODE13_PC_TO_PREFIX "${MODE13_PC_TO_PREFIX}")
configure_file(cmake/mode13.pc.in ${CMAKE_CURRENT_BINARY_DIR}/mode13.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mode13.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig
        COMPONENT dev)

# The Debian packages: `cpack -G DEB --config build/CPackConfig.cmake` makes
# mode13_VERSION_ARCH.deb and mode13-dev_VERSION_ARCH.deb.
set(CPACK_PACKAGE_NAME mode13)
set(CPACK_PACKAGE_VENDOR "mode13")
set(CPACK_PACKAGE_CONTACT "mode13 maintainers <mode13@example.org>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime dev)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_STRIP_FILES TRUE)  # the executable without its debug information
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${CPACK_PACKAGE_CONTACT}")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME mode13)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SECTION graphics)
set(CPACK_COMPONENT_RUNTIME_DESCRIPTION "${PROJECT_DESCRIPTION}
 The mode13 executable (render, demo, capture, bench, palette) and its run-time files:
 the built-in meshes, palettes, example scenes and music in /usr/share/mode13.")
set(CPACK_DEBIAN_DEV_PACKAGE_NAME mode13-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_COMPONENT_DEV_DESCRIPTION "mode13's libraries and headers
 Static libraries, headers, the CMake package (find_package(mode13)), mode13.pc and the
 examples (in /usr/share/doc/mode13-dev/examples) for programs written against mode13.")
# Declared by hand (checked by tests/check_package.sh). mode13: what the executable loads,
# and Mesa's drivers for the window (GLFW dlopens libGL) and OSMesa (dlopened).
# mode13-dev: mode13 (the run-time files data_dir() names) and the -dev package of each
# library the CMake package and mode13.pc ask for.
set(CPACK_DEBIAN_RUNTIME_PACKAGE_DEPENDS
    "libc6, libstdc++6, libgcc-s1, libpng16-16, libtomlplusplus3")
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS
    "mode13 (= ${PROJECT_VERSION}), libpng-dev, zlib1g-dev, libtomlplusplus-dev")
if(MODE13_BUILD_PLATFORM)
  string(APPEND CPACK_DEBIAN_RUNTIME_PACKAGE_DEPENDS
         ", libglfw3, libgif7, libosmesa6, libgl1, libgl1-mesa-dri, libopenmpt0, libsdl2-2.0-0, libavformat59, libavcodec59, libavutil57, libswscale6")
  string(APPEND CPACK_DEBIAN_DEV_PACKAGE_DEPENDS
         ", libglfw3-dev, libgif-dev, libopenmpt-dev, pkg-config, libsdl2-dev, libavformat-dev, libavcodec-dev, libavutil-dev, libswscale-dev")
endif()
include(CPack)
