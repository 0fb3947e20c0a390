# MuJoCo 2.2.2 tasks in one plugin; tasks/*.cpp and tests/test_*.cpp are picked up
# by glob. The sources compile once into an object library that both the plugin
# module and the test executables use.
file(GLOB mujoco_task_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tasks/*.cpp)
file(GLOB mujoco_render_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/render/*.cpp)
add_library(mujoco_objects OBJECT
  model_cache.cpp
  model_lookup.cpp
  mujoco_errors.cpp
  mujoco_task.cpp
  task_table.cpp
  ${mujoco_task_sources}
  ${mujoco_render_sources})
set_target_properties(mujoco_objects PROPERTIES
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(mujoco_objects PUBLIC ho2_framework ho2_tasks mujoco::mujoco OpenGL::EGL OpenGL::OpenGL ${CMAKE_DL_LIBS})
target_include_directories(mujoco_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Where the plugin looks for its MJCF files (the model_dir setting overrides both).
target_compile_definitions(mujoco_objects PRIVATE
  HO2_MUJOCO_SOURCE_MODEL_DIR="${CMAKE_CURRENT_SOURCE_DIR}/models"
  HO2_MUJOCO_INSTALL_MODEL_DIR="${CMAKE_INSTALL_FULL_DATADIR}/ho2/mujoco/models")
install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ho2/mujoco/models)

ho2_add_plugin(mujoco
  SOURCES $<TARGET_OBJECTS:mujoco_objects>
  LIBS mujoco::mujoco ho2::tasks OpenGL::EGL OpenGL::OpenGL ${CMAKE_DL_LIBS}
  CONFORMANCE
    "task=goto_targets,body=ball"
    "task=goto_targets,body=ant"
    "task=goto_targets,body=quad"
    "task=hopper"
    "task=walker2d"
    "task=halfcheetah"
    "task=ant"
    "task=ant,contact_forces=true"
    "task=ball_in_cup"
    "task=stacking")

file(GLOB mujoco_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.cpp)
foreach(test_source ${mujoco_test_sources})
  get_filename_component(test_stem ${test_source} NAME_WE)
  ho2_add_test(NAME mujoco_${test_stem} SOURCES ${test_source} $<TARGET_OBJECTS:mujoco_objects>
               LIBS mujoco_objects ho2::conformance LABELS mujoco)
endforeach()
