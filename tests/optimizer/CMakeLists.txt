ho2_add_test(NAME test_optimizer_conformance SOURCES test_optimizer_conformance.cpp LIBS ho2::conformance)
