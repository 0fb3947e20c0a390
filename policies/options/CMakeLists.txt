ho2_add_plugin(options SOURCES options_policy.cpp register_options.cpp)
