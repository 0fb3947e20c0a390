# The template plugin library: one plugin of each kind in libho2_template.so.
#
# This file builds both inside the ho2 source tree (picked up by the top-level glob)
# and as a project of its own against an installed ho2:
#   cmake -S my_plugin -B build -DCMAKE_PREFIX_PATH=<ho2 install prefix>
if(NOT TARGET ho2_framework)
  cmake_minimum_required(VERSION 3.25)
  project(ho2_template LANGUAGES CXX)
  find_package(ho2 REQUIRED)
endif()

# `ho2 conformance libho2_template.so` runs each plugin's suite (one ctest in tree).
ho2_add_plugin(template
  SOURCES template_simulator.cpp template_policy.cpp template_inference.cpp template_optimizer.cpp
          template_plugin.cpp
  LIBS ho2::options)

# The unit tests use the project's doctest main, so they build in the ho2 tree only.
if(COMMAND ho2_add_test)
  ho2_add_test(NAME template_tests
    SOURCES tests/test_template.cpp template_simulator.cpp template_policy.cpp template_inference.cpp
            template_optimizer.cpp
    LIBS ho2::options ho2::conformance)
endif()
