#pragma once
// The one way a user's string is shown in an error line. Every byte a
// terminal could act on — control bytes (ESC, CR, newline), DEL and every
// non-ASCII byte — is written as \xNN, so a CSV cell or a --set value holding
// escape sequences cannot drive the user's terminal or break the one-line
// error convention. The result is printable ASCII, so escaping it again
// changes nothing: cli::print_error escapes every error line as a whole, and
// quoted_text() marks a value inside one.
#include <string>
#include <string_view>

namespace imb {

inline std::string escaped(std::string_view text) {
  static const char* const hex = "0123456789ABCDEF";
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c >= 0x7F) {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += ch;
    }
  }
  return out;
}

// 'TEXT', escaped: how an error quotes a value, a key or a cell.
inline std::string quoted_text(std::string_view text) { return "'" + escaped(text) + "'"; }

}  // namespace imb
