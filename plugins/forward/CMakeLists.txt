ho2_add_plugin(forward SOURCES forward_inference.cpp register_forward.cpp LIBS ho2::options CONFORMANCE "default" "action_conditioning=false")
ho2_add_test(NAME forward_tests SOURCES tests/test_forward.cpp forward_inference.cpp LIBS ho2::options ho2::conformance)
