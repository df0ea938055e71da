#pragma once
// gnuplot, the one plotting program of the host commands, run without a shell.
// No path goes into a script: scripts name their files relative to the folder
// gnuplot runs in, and every other string (titles, variant and scenario names)
// goes through quoted().
#include <filesystem>
#include <string>
#include <vector>

#include "tools/common/atomic_file.hpp"

namespace imb::gnuplot {

// 'text' as a gnuplot single-quoted string: quotes doubled, control
// characters (newlines above all) blanked, so a title or path cannot end the
// string or the line. Inside single quotes gnuplot expands nothing: no
// backslash escapes, no `command` substitution, no @macro.
std::string quoted(const std::string& text);

// True when `gnuplot --version` runs.
bool available();

// Renders the PNGs `pngs` (names in `dir`) into `out`: `script` is written to
// a throw-away temporary in `dir` and run there by gnuplot, and must write each
// PNG to its StagedFiles::temporary_name, which `out` adopts. Each must then be
// a complete PNG (check_png), so it appears at out.commit() or not at all.
// Throws std::runtime_error "cannot run gnuplot", "gnuplot failed (status N)"
// or check_png's error, followed by `context`.
void render_into(StagedFiles& out, const std::filesystem::path& dir, const std::string& script,
                 const std::vector<std::string>& pngs, const std::string& context);

// Throws std::runtime_error "NAME: not a complete PNG (…)" unless `file` starts
// with the PNG signature and ends with an IEND chunk; NAME names it.
void check_png(const std::filesystem::path& file, const std::string& name);

}  // namespace imb::gnuplot
