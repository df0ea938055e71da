#pragma once
// The one numeric parser of the host tools (docs/cli.md, "Numbers"): every
// number a user gives — a command-line flag, a `--set` value, a TOML key, a
// CSV cell — is read here, into the type it is stored in, or refused with
// "bad value 'TEXT' for WHAT: expected …" (std::invalid_argument).
//
// The rules, decided once:
//  - the whole text is the number: no spaces, no trailing characters, not empty;
//  - decimal only (std::from_chars); one leading '+' is allowed before a digit
//    or '.', so "+1.5" (printf's "%+g") reads, "+-1", "++1" and "+" do not;
//  - an integer is an exact decimal integer ("1e3" and "1.0" are not), in the
//    range of its destination type T and of [lo, hi]: nothing wraps or saturates;
//  - a real is finite (nan and inf are refused however spelled) and is read
//    straight into T, correctly rounded: a value T cannot hold (1e39 for a
//    float, 1e-50 that would become 0) is refused, never turned into inf or 0.
//    A real already read as a double (a TOML float) is checked the same way
//    by real_in_range, and rounded into T as a cast always did.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <utility>

#include "tools/common/quoted_text.hpp"

namespace imb::number {

// Shortest text that reads back as the same value of its type (0.999f is
// "0.999"): range bounds in errors.
template <class T>
  requires std::is_floating_point_v<T>
std::string format_number(T x) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x);
  return ec == std::errc{} ? std::string(buf, end) : std::to_string(x);
}

template <class T>
using Bound = std::type_identity_t<T>;  // lo and hi take T from the destination

[[noreturn]] inline void refuse(std::string_view text, std::string_view what, const std::string& expected) {
  throw std::invalid_argument("bad value " + quoted_text(text) + " for " + std::string(what) + ": expected " +
                              expected);
}

template <class T>
std::string integer_expected(T lo, T hi) {
  return "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
}

template <class T>
std::string real_expected(T lo, T hi) {
  const bool no_lo = lo == std::numeric_limits<T>::lowest(), no_hi = hi == std::numeric_limits<T>::max();
  const std::string finite = std::is_same_v<T, float> ? "a finite number in the range of a float" : "a finite number";
  if (no_lo && no_hi) return finite;
  if (no_hi) return finite + " >= " + format_number(lo);
  if (no_lo) return finite + " <= " + format_number(hi);
  return "a number in [" + format_number(lo) + ", " + format_number(hi) + "]";
}

// The text from_chars reads: without its one allowed leading '+'.
inline std::string_view without_plus(std::string_view text) {
  if (text.size() >= 2 && text[0] == '+' && (text[1] == '.' || (text[1] >= '0' && text[1] <= '9')))
    return text.substr(1);
  return text;
}

// An integer already read (a TOML int64) checked into T and [lo, hi].
template <class T, class From>
  requires std::is_integral_v<T> && std::is_integral_v<From>
T integer_in_range(From value, std::string_view what, Bound<T> lo = std::numeric_limits<T>::min(),
                   Bound<T> hi = std::numeric_limits<T>::max()) {
  if (std::cmp_less(value, lo) || std::cmp_greater(value, hi))
    refuse(std::to_string(value), what, integer_expected<T>(lo, hi));
  return static_cast<T>(value);
}

template <class T>
  requires std::is_integral_v<T> && (!std::is_same_v<T, bool>)
T parse_integer(std::string_view text, std::string_view what, Bound<T> lo = std::numeric_limits<T>::min(),
                Bound<T> hi = std::numeric_limits<T>::max()) {
  const std::string_view digits = without_plus(text);
  T value{};
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (digits.empty() || ec != std::errc{} || end != digits.data() + digits.size() || value < lo || value > hi)
    refuse(text, what, integer_expected<T>(lo, hi));
  return value;
}

// A double already read (a TOML float) rounded into T and checked: finite,
// finite in T, not a non-zero that T rounds to 0, in [lo, hi]. `text` is what
// the error quotes.
template <class T>
  requires std::is_floating_point_v<T>
T real_in_range(double value, std::string_view text, std::string_view what,
                Bound<T> lo = std::numeric_limits<T>::lowest(), Bound<T> hi = std::numeric_limits<T>::max()) {
  const T rounded = static_cast<T>(value);
  if (!std::isfinite(value) || !std::isfinite(rounded) || (rounded == 0 && value != 0) || rounded < lo ||
      rounded > hi)
    refuse(text, what, real_expected<T>(lo, hi));
  return rounded;
}

template <class T>
  requires std::is_floating_point_v<T>
T parse_real(std::string_view text, std::string_view what, Bound<T> lo = std::numeric_limits<T>::lowest(),
             Bound<T> hi = std::numeric_limits<T>::max()) {
  const std::string_view digits = without_plus(text);
  T value{};
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  // out of range: from_chars leaves value alone, so no 1e39 -> inf, no 1e-50 -> 0
  if (digits.empty() || ec != std::errc{} || end != digits.data() + digits.size() || !std::isfinite(value) ||
      value < lo || value > hi)
    refuse(text, what, real_expected<T>(lo, hi));
  return value;
}

// parse_integer or parse_real, by T.
template <class T>
T parse(std::string_view text, std::string_view what, Bound<T> lo, Bound<T> hi) {
  if constexpr (std::is_floating_point_v<T>) return parse_real<T>(text, what, lo, hi);
  else return parse_integer<T>(text, what, lo, hi);
}

}  // namespace imb::number
