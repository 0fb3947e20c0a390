# Install rules and the exported CMake package `ho2`: an out-of-tree project does
#   find_package(ho2 REQUIRED)
#   ho2_add_plugin(my_sim SOURCES my_sim.cpp)
include(CMakePackageConfigHelpers)

install(TARGETS ho2_framework EXPORT ho2Targets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET ho2_cli)
  install(TARGETS ho2_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/framework/include/ho2 DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/ho2/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ho2)

set(ho2_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/ho2)
install(EXPORT ho2Targets NAMESPACE ho2:: DESTINATION ${ho2_cmake_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/framework/cmake/ho2Config.cmake.in
  ${PROJECT_BINARY_DIR}/ho2Config.cmake INSTALL_DESTINATION ${ho2_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ho2ConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ho2Config.cmake ${PROJECT_BINARY_DIR}/ho2ConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/framework/cmake/Ho2Plugin.cmake
  ${PROJECT_SOURCE_DIR}/framework/cmake/Ho2Flags.cmake
  ${PROJECT_SOURCE_DIR}/framework/cmake/Ho2Dependencies.cmake
  DESTINATION ${ho2_cmake_dir})
