# Defines `ho2_bullet_scene`: the Bullet world building of the `bullet` plugin
# (room, bodies, motors, sensors) as a static library, so that the plugin, its tests
# and framework/bench/bench_simulators compile the very same code. Include it from
# any CMakeLists.txt; the first include defines the target.
#
# Debian ships Bullet 3.24 twice: libX.so in single precision and libX-float64.so
# built with BT_USE_DOUBLE_PRECISION. Headers and libraries must agree on btScalar
# (a mismatch links against missing symbols or corrupts every btVector3), so the
# double-precision set is linked and the define is exported with it. Its
# BulletConfig.cmake holds paths relative to /usr, hence the explicit paths here.
include_guard(GLOBAL)

find_path(HO2_BULLET_INCLUDE_DIR btBulletDynamicsCommon.h PATH_SUFFIXES bullet REQUIRED)
foreach(component BulletDynamics BulletCollision LinearMath)
  find_library(HO2_BULLET_${component}_LIBRARY ${component}-float64 REQUIRED)
endforeach()

add_library(ho2_bullet_scene STATIC
  ${CMAKE_CURRENT_LIST_DIR}/ant_body.cpp
  ${CMAKE_CURRENT_LIST_DIR}/ball_body.cpp
  ${CMAKE_CURRENT_LIST_DIR}/bullet_scene.cpp
  ${CMAKE_CURRENT_LIST_DIR}/torso_sensors.cpp)
set_target_properties(ho2_bullet_scene PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(ho2_bullet_scene PUBLIC ${CMAKE_CURRENT_LIST_DIR})
target_include_directories(ho2_bullet_scene SYSTEM PUBLIC ${HO2_BULLET_INCLUDE_DIR})
target_compile_definitions(ho2_bullet_scene PUBLIC BT_USE_DOUBLE_PRECISION)
target_compile_features(ho2_bullet_scene PUBLIC cxx_std_20)
# The framework and the task library for their headers (ho2/tasks/goto_targets.hpp's PlanarPoint).
target_link_libraries(ho2_bullet_scene PUBLIC ho2_framework ho2_tasks
  ${HO2_BULLET_BulletDynamics_LIBRARY} ${HO2_BULLET_BulletCollision_LIBRARY} ${HO2_BULLET_LinearMath_LIBRARY})
