// toml++'s implementation, compiled once with the fuzz flags (instrumented,
// so UB inside the parser is caught) for the three TOML-reading targets.
#define TOML_IMPLEMENTATION
#include <toml++/toml.h>
