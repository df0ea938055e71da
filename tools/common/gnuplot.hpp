#pragma once
// gnuplot, the one plotting program of the host commands, run without a shell.
#include <filesystem>
#include <string>

namespace imb::gnuplot {

// 'text' as a gnuplot single-quoted string: quotes doubled, control
// characters blanked, so a title or path cannot end the string.
std::string quoted(const std::string& text);

// True when `gnuplot --version` runs.
bool available();

// Runs `gnuplot SCRIPT` in `dir`. Throws std::runtime_error "cannot run
// gnuplot" or "gnuplot failed (status N)", followed by `context`.
void render(const std::string& script, const std::filesystem::path& dir, const std::string& context);

}  // namespace imb::gnuplot
