#pragma once
// The one strict TOML reader of the host tools (train config, runtime
// overrides, fault scenarios): the file read under the input policy
// (tools/common/input_file.hpp: regular file, at most 1 MiB), ASCII- and
// nesting-checked before toml++ sees it, with errors that name the file and
// line, and typed reads of single values that never convert.
//
// ASCII: toml++ up to 3.4 (Debian 12 ships 3.3) reaches __builtin_unreachable,
// i.e. undefined behaviour, on some non-ASCII input (marzer/tomlplusplus#190,
// #295; found again by tests/fuzz/fuzz_scenario). Every configuration file of
// this project is ASCII, so refusing the rest costs nothing and closes the hole.
//
// Nesting: toml++ recurses once per level when it finishes a parse
// (parser::update_region_ends) and when it destroys a table, and so do our own
// walks (train_config's read_table); a header of 20,000 dotted keys overflowed
// the stack (SIGSEGV). toml++ bounds only arrays and inline tables (256), not
// dotted keys or headers. Our files nest 3 levels deep at most, so every form
// is refused beyond kMaxNesting levels before toml++ parses anything.
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <toml++/toml.h>
#include <vector>

#include "tools/common/input_file.hpp"

namespace imb::toml_file {

// Levels a value may sit below the root: each component of a [header] or
// [[header]] (+1 for the array of tables), each component of a dotted key,
// and each array or inline table a value is inside of.
inline constexpr int kMaxNesting = 32;

namespace detail {

[[noreturn]] inline void refuse_at(const std::string& path, int line, const std::string& what) {
  throw std::runtime_error(path + " line " + std::to_string(line) + ": " + what);
}

inline void check_ascii(const std::string& path, std::string_view text) {
  int line = 1;
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\n') ++line;
    if (c >= 0x80) {
      static const char* const hex = "0123456789ABCDEF";
      refuse_at(path, line, std::string("non-ASCII byte 0x") + hex[c >> 4] + hex[c & 15] +
                                " (configuration files must be ASCII)");
    }
  }
}

// Measures the nesting of every key and value with a lexer that knows just
// enough TOML: strings (all four kinds) and comments are skipped; a key's
// dots, '[' and '{' count levels; ',' and a closing bracket return to the
// level of the enclosing array or table. Invalid TOML may be over-counted
// (then refused for nesting instead of syntax), never under-counted.
class NestingLexer {
 public:
  NestingLexer(const std::string& path, std::string_view text) : path_(path), text_(text) {}

  void run() {
    while (at_ < text_.size()) {
      const char c = text_[at_];
      if (c == '\n') {
        ++line_;
        ++at_;
        if (open_.empty()) start_line();
      } else if (c == '#') {
        while (at_ < text_.size() && text_[at_] != '\n') ++at_;
      } else if (c == '"' || c == '\'') {
        skip_string(c);
      } else {
        symbol(c);
        ++at_;
      }
    }
  }

 private:
  enum class Mode { line_start, header, key, value };
  struct Open {
    char kind;  // '[' array or '{' inline table
    int depth;  // the level of the key or value that opened it
  };

  void start_line() {
    mode_ = Mode::line_start;
    depth_ = table_depth_;
  }
  void enter(int depth) {
    if (depth > kMaxNesting)
      refuse_at(path_, line_, "nesting deeper than " + std::to_string(kMaxNesting) + " levels");
    depth_ = depth;
  }

  void symbol(char c) {
    if (c == ' ' || c == '\t' || c == '\r') return;
    switch (mode_) {
      case Mode::line_start:
        if (c == '[') {  // [table] or [[array of tables]]
          mode_ = Mode::header;
          header_levels_ = 1;
          if (at_ + 1 < text_.size() && text_[at_ + 1] == '[') {
            ++at_;
            ++header_levels_;
          }
          enter(header_levels_);
          return;
        }
        mode_ = Mode::key;
        enter(table_depth_ + 1);
        return;
      case Mode::header:
        if (c == '.') enter(++header_levels_);
        if (c == ']') {  // anything after it on the line counts as a key (over-counts junk, never under)
          table_depth_ = header_levels_;
          if (at_ + 1 < text_.size() && text_[at_ + 1] == ']') ++at_;
          start_line();
        }
        return;
      case Mode::key:
        if (c == '.') enter(depth_ + 1);
        if (c == '=') mode_ = Mode::value;
        if (c == ',' || c == '}' || c == ']') value_symbol(c);  // `{}`, `{a=1,}`: back to the enclosing level
        return;
      case Mode::value:
        value_symbol(c);
        return;
    }
  }

  void value_symbol(char c) {
    if (c == '[' || c == '{') {
      open_.push_back({c, depth_});
      enter(depth_ + 1);
      if (c == '{') mode_ = Mode::key;
    } else if (c == ',' && !open_.empty()) {
      enter(open_.back().depth + 1);
      if (open_.back().kind == '{') mode_ = Mode::key;
    } else if ((c == ']' || c == '}') && !open_.empty()) {
      depth_ = open_.back().depth;
      open_.pop_back();
      mode_ = Mode::value;
    }
  }

  // From an opening quote to after the closing one; """ and ''' may span lines.
  void skip_string(char quote) {
    const std::string triple(3, quote);
    const bool multi = text_.substr(at_, 3) == triple;
    at_ += multi ? 3 : 1;
    while (at_ < text_.size()) {
      const char c = text_[at_];
      if (c == '\\' && quote == '"') {
        at_ += 2;  // an escaped character, a quote included
        continue;
      }
      if (c == '\n') {
        if (!multi) return;  // unterminated: toml++ reports it; run() counts the newline
        ++line_;
      }
      if (c == quote && (!multi || text_.substr(at_, 3) == triple)) {
        at_ += multi ? 3 : 1;
        while (multi && at_ < text_.size() && text_[at_] == quote) ++at_;  // up to 2 quotes end the content
        return;
      }
      ++at_;
    }
  }

  const std::string& path_;
  std::string_view text_;
  std::size_t at_ = 0;
  int line_ = 1;
  Mode mode_ = Mode::line_start;
  int depth_ = 0;
  int table_depth_ = 0;    // levels of the current [header]
  int header_levels_ = 0;  // levels of the header being read
  std::vector<Open> open_;
};

}  // namespace detail

// Throws std::runtime_error "PATH line N: nesting deeper than 32 levels" when
// `text` nests deeper than kMaxNesting anywhere.
inline void check_nesting(const std::string& path, std::string_view text) {
  detail::NestingLexer(path, text).run();
}

// Reads `path` under the input policy (cli::FileError when refused) and
// parses it; throws std::runtime_error "PATH line N: …" on a non-ASCII byte
// or too deep nesting, and toml::parse_error on text that is not TOML.
inline toml::table parse_ascii(const std::string& path) {
  const std::string text = read_input_file(path, input_kind::kToml);
  detail::check_ascii(path, text);
  check_nesting(path, text);
  return toml::parse(text, path);
}

// "line N: " of a node (or of a parse error's source), "" when unknown.
inline std::string line_prefix(const toml::source_region& where) {
  return where.begin.line ? "line " + std::to_string(where.begin.line) + ": " : std::string();
}

// parse_ascii with a syntax error as std::runtime_error
// "PATH: line N: TOML parse error: WHAT".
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
