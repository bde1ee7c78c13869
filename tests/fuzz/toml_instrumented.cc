// toml++'s implementation compiled into a fuzz executable. The engine links the system's
// libtomlplusplus.so, which is built without libFuzzer's coverage instrumentation or the
// sanitizers; the definitions here (the same headers, the same configuration) take precedence over
// the library's, so that the TOML parser the engine calls is instrumented and libFuzzer can steer
// inputs through it. Only the libFuzzer executables have it; the corpus replay tests use the
// library as the engine does.
#define TOML_IMPLEMENTATION
#include <toml++/toml.h>
