#pragma once
// The system headers of the tests that use std::regex. GCC 12 under the
// sanitizer build (-O1 -fsanitize) raises -Wmaybe-uninitialized inside
// libstdc++'s std::regex/std::function code; it is silenced for these
// headers' own lines, not for the tests that include this file.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
