include(${CMAKE_CURRENT_SOURCE_DIR}/bullet_scene.cmake)

ho2_add_plugin(bullet
  SOURCES bullet_goto_targets.cpp bullet_plugin.cpp
  LIBS ho2_bullet_scene ho2::tasks
  CONFORMANCE "task=goto_targets,body=ball" "task=goto_targets,body=ant")

ho2_add_test(NAME bullet_tests
  SOURCES tests/test_bullet_spec.cpp tests/test_bullet_contract.cpp tests/test_bullet_physics.cpp
          bullet_goto_targets.cpp
  LIBS ho2_bullet_scene ho2::tasks ho2::conformance
  TIMEOUT 300)
