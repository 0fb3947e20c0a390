ho2_add_plugin(mixture SOURCES mixture_policy.cpp register_mixture.cpp)
