ho2_add_plugin(pointmass
  SOURCES pointmass.cpp pointmass_plugin.cpp
  LIBS ho2::tasks
  CONFORMANCE
    "default"
    "room_half_size=3.0,min_spacing=1.5,max_episode_steps=300"
    "control_dt=0.02,damping=50.0,max_accel=1000.0")

ho2_add_test(NAME pointmass_tests
  SOURCES tests/test_pointmass.cpp tests/test_goto_targets.cpp pointmass.cpp
  LIBS ho2::tasks ho2::conformance)
if(TARGET pointmass_tests)
  target_include_directories(pointmass_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()
