#pragma once
// The one strict TOML reader of the host tools (train config, runtime
// overrides, fault scenarios): ASCII-checked parsing with errors that name
// the file and line, and typed reads of single values that never convert.
//
// ASCII: toml++ up to 3.4 (Debian 12 ships 3.3) reaches __builtin_unreachable,
// i.e. undefined behaviour, on some non-ASCII input (marzer/tomlplusplus#190,
// #295; found again by tests/fuzz/fuzz_scenario). Every configuration file of
// this project is ASCII, so refusing the rest costs nothing and closes the hole.
#include <cmath>
#include <cstdint>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <toml++/toml.h>

namespace imb::toml_file {

// Throws std::runtime_error "PATH line N: …" on a non-ASCII byte, and
// toml::parse_error (as toml::parse_file does) on a file that cannot be read
// or is not TOML.
inline toml::table parse_ascii(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return toml::parse_file(path);  // toml++'s own "cannot open" error
  std::ostringstream bytes;
  bytes << in.rdbuf();
  const std::string text = bytes.str();
  int line = 1;
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n') ++line;
    if (c >= 0x80) {
      static const char* const hex = "0123456789ABCDEF";
      throw std::runtime_error(path + " line " + std::to_string(line) + ": non-ASCII byte 0x" + hex[c >> 4] +
                               hex[c & 15] + " (configuration files must be ASCII)");
    }
  }
  return toml::parse(text, path);
}

// "line N: " of a node (or of a parse error's source), "" when unknown.
inline std::string line_prefix(const toml::source_region& where) {
  return where.begin.line ? "line " + std::to_string(where.begin.line) + ": " : std::string();
}

// parse_ascii with a syntax error as std::runtime_error
// "PATH: line N: TOML parse error: WHAT" (no line when the file cannot be read).
inline toml::table parse_strict(const std::string& path) {
  try {
    return parse_ascii(path);
  } catch (const toml::parse_error& e) {
    throw std::runtime_error(path + ": " + line_prefix(e.source()) + "TOML parse error: " +
                             std::string(e.description()));
  }
}

// A TOML integer, exactly: 1.7, nan or "1" are not integers.
inline std::optional<std::int64_t> exact_integer(const toml::node& n) {
  return n.is_integer() ? n.value_exact<std::int64_t>() : std::nullopt;
}

// A TOML integer or float that is finite; nothing else.
inline std::optional<double> finite_number(const toml::node& n) {
  if (!n.is_integer() && !n.is_floating_point()) return std::nullopt;
  const std::optional<double> v = n.value<double>();
  return v && std::isfinite(*v) ? v : std::nullopt;
}

// The first key of `t` not in `known`, if any.
inline std::optional<std::string> unknown_key(const toml::table& t, std::initializer_list<std::string_view> known) {
  for (const auto& [k, v] : t) {
    bool ok = false;
    for (auto key : known) ok = ok || k.str() == key;
    if (!ok) return std::string(k.str());
  }
  return std::nullopt;
}

}  // namespace imb::toml_file
