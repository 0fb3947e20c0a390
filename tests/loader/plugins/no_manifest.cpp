// A perfectly good shared library that is not an ho2 plugin.
extern "C" __attribute__((visibility("default"))) int some_function() { return 42; }
