#pragma once
// IMBRT_LOAD_TIME marks code that runs once at load time (validation, the
// loader's checks and conversions) or only for rare blob formats: on a
// microcontroller it is compiled for size, since its speed does not matter
// and its flash does; elsewhere it changes nothing. (Not [[gnu::cold]]: that
// also marks every path into the loader unlikely, and so compiles the callers'
// hot code for size too.)
#if defined(__arm__) && !defined(__linux__)
#define IMBRT_LOAD_TIME [[gnu::optimize("Os")]]
#else
#define IMBRT_LOAD_TIME
#endif
