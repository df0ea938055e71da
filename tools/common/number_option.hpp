#pragma once
// Numeric command-line options through the one numeric parser
// (tools/common/number_parse.hpp): CLI11's own conversion wraps -1 into an
// unsigned, saturates 2^64 and reads 1e23 as an integer, so no numeric flag
// uses it. A refused value is a usage error (exit 2) whose line names the
// flag: "bad value '-1' for --seed: expected an integer in [0, 2147483647]".
#include <CLI/CLI.hpp>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "tools/common/number_parse.hpp"

namespace imb::cli {

namespace detail {

// "--jobs" of "--jobs,-j": the name the error line quotes.
inline std::string option_label(const std::string& flags) {
  std::vector<std::string> names;
  std::string name;
  for (const char c : flags + ",") {
    if (c != ',') {
      name += c;
      continue;
    }
    if (!name.empty()) names.push_back(name);
    name.clear();
  }
  for (const auto& n : names)
    if (n.rfind("--", 0) == 0) return n;
  return names.empty() ? flags : names.front();
}

template <class T>
const char* number_type_name() {
  if constexpr (std::is_floating_point_v<T>) return "FLOAT";
  else if constexpr (std::is_unsigned_v<T>) return "UINT";
  else return "INT";
}

template <class T>
std::string default_text(const T& value) {
  if constexpr (std::is_floating_point_v<T>) return number::format_number(value);
  else return std::to_string(value);
}

template <class T>
T parse_flag_value(const std::string& text, const std::string& label, T lo, T hi) {
  try {
    return number::parse<T>(text, label, lo, hi);
  } catch (const std::invalid_argument& e) {
    throw CLI::ValidationError(e.what());  // a ParseError: main prints it, exit 2
  }
}

}  // namespace detail

// `dest` must outlive the parse (a member of the command's shared options).
// capture_default_str() on the result shows dest's value as the default.
template <class T>
  requires std::is_arithmetic_v<T>
CLI::Option* add_number_option(CLI::App& cmd, const std::string& flags, T& dest, const std::string& description,
                               std::type_identity_t<T> lo = std::numeric_limits<T>::lowest(),
                               std::type_identity_t<T> hi = std::numeric_limits<T>::max()) {
  const std::string label = detail::option_label(flags);
  CLI::Option* opt = cmd.add_option_function<std::string>(
      flags, [&dest, label, lo, hi](const std::string& text) { dest = detail::parse_flag_value(text, label, lo, hi); },
      description);
  opt->type_name(detail::number_type_name<T>());
  opt->default_function([&dest] { return detail::default_text(dest); });
  return opt;
}

// A list of numbers: repeated values (--sweep-lengths 10 20) and, with a
// `separator`, items within one value (--seeds 10,20). The items are split
// here, not by CLI11, which drops empty ones: "1,,2" is refused like any
// other bad value.
template <class T>
  requires std::is_arithmetic_v<T>
CLI::Option* add_number_list_option(CLI::App& cmd, const std::string& flags, std::vector<T>& dest,
                                    const std::string& description, std::type_identity_t<T> lo,
                                    std::type_identity_t<T> hi, char separator = '\0') {
  const std::string label = detail::option_label(flags);
  CLI::Option* opt = cmd.add_option_function<std::vector<std::string>>(
      flags,
      [&dest, label, lo, hi, separator](const std::vector<std::string>& texts) {
        std::vector<T> values;
        for (const std::string& text : texts) {
          std::size_t start = 0;
          for (;;) {
            const std::size_t end = separator == '\0' ? std::string::npos : text.find(separator, start);
            values.push_back(detail::parse_flag_value<T>(text.substr(start, end - start), label, lo, hi));
            if (end == std::string::npos) break;
            start = end + 1;
          }
        }
        dest = values;
      },
      description);
  opt->type_name(detail::number_type_name<T>());
  opt->default_function([&dest, separator] {
    std::string s;
    for (const T& v : dest) s += (s.empty() ? "" : std::string(1, separator == '\0' ? ' ' : separator)) +
                                 detail::default_text(v);
    return s;
  });
  return opt;
}

}  // namespace imb::cli
