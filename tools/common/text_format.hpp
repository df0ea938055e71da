#pragma once
// printf-style number formatting for the markdown reports (campaign, hil).
#include <cstdio>
#include <string>

namespace imb::text {

inline std::string fmt(const char* format, double v) {
  char b[64];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

inline std::string pct(double fraction) { return fmt("%.1f %%", 100.0 * fraction); }

}  // namespace imb::text
