# Install rules and the exported CMake package `ho2`: an out-of-tree project does
#   find_package(ho2 REQUIRED)
#   ho2_add_plugin(my_sim SOURCES my_sim.cpp)
#
# Components: `ho2` is the framework (libho2.so, the ho2 program, headers, CMake
# package), enough to build and load out-of-tree plugins; `plugins` is the project's
# own plugin libraries (lib/ho2/plugins). `cmake --install BUILD --component ho2`
# installs the framework alone.
include(CMakePackageConfigHelpers)

# The installed program finds the installed libho2.so next to it, wherever the
# prefix is (also under `cmake --install --prefix`): a relative RPATH.
file(RELATIVE_PATH ho2_bin_to_lib ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
set_target_properties(ho2_framework PROPERTIES INSTALL_RPATH "$ORIGIN")

install(TARGETS ho2_framework EXPORT ho2Targets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT ho2
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT ho2
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT ho2)
if(TARGET ho2_cli)
  set_target_properties(ho2_cli PROPERTIES INSTALL_RPATH "$ORIGIN/${ho2_bin_to_lib}")
  install(TARGETS ho2_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT ho2)
endif()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/framework/include/ho2 DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT ho2)
install(FILES ${PROJECT_BINARY_DIR}/include/ho2/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ho2
  COMPONENT ho2)

set(ho2_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/ho2)
install(EXPORT ho2Targets NAMESPACE ho2:: DESTINATION ${ho2_cmake_dir} COMPONENT ho2)
configure_package_config_file(${PROJECT_SOURCE_DIR}/framework/cmake/ho2Config.cmake.in
  ${PROJECT_BINARY_DIR}/ho2Config.cmake INSTALL_DESTINATION ${ho2_cmake_dir}
  PATH_VARS CMAKE_INSTALL_LIBDIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ho2ConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
# Ho2Dependencies.cmake is not installed: consumers need only the framework's
# public dependencies, which ho2Config.cmake finds itself.
install(FILES ${PROJECT_BINARY_DIR}/ho2Config.cmake ${PROJECT_BINARY_DIR}/ho2ConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/framework/cmake/Ho2Plugin.cmake
  ${PROJECT_SOURCE_DIR}/framework/cmake/Ho2Flags.cmake
  DESTINATION ${ho2_cmake_dir} COMPONENT ho2)
