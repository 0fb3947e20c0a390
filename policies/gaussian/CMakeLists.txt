ho2_add_plugin(gaussian SOURCES gaussian_policy.cpp register_gaussian.cpp)
