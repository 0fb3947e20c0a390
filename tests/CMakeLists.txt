# The framework's own tests; plugin tests live in each plugin folder.
add_library(ho2_doctest_main STATIC doctest_main.cpp)
target_link_libraries(ho2_doctest_main PUBLIC doctest::doctest)

file(GLOB test_lists CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
list(SORT test_lists)
foreach(list_file ${test_lists})
  get_filename_component(test_dir ${list_file} DIRECTORY)
  add_subdirectory(${test_dir})
endforeach()
