ho2_add_plugin(sampled SOURCES sampled_inference.cpp register_sampled.cpp LIBS ho2::options CONFORMANCE "default" "source=fresh")
ho2_add_test(NAME sampled_tests SOURCES tests/test_sampled.cpp sampled_inference.cpp LIBS ho2::options ho2::conformance)
