#pragma once
// Parses a TOML configuration file with toml++ after checking that it is
// ASCII. toml++ up to 3.4 (Debian 12 ships 3.3) reaches __builtin_unreachable,
// i.e. undefined behaviour, on some non-ASCII input (marzer/tomlplusplus#190,
// #295; found again by tests/fuzz/fuzz_scenario). Every configuration file of
// this project is ASCII, so refusing the rest costs nothing and closes the hole.
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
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

}  // namespace imb::toml_file
