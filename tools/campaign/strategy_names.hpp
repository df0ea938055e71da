#pragma once
// Strategy names as the campaign's command line, scenario files and reports
// spell them (imbrt::to_string(Strategy)), parsed back.
#include <string_view>

#include "core/control/strategy.hpp"

namespace imb::campaign {

// False if `name` is none of the strategies' names.
inline bool strategy_from_string(std::string_view name, imbrt::Strategy& out) {
  for (int i = 0; i < imbrt::kStrategyCount; ++i) {
    const auto s = static_cast<imbrt::Strategy>(i);
    if (name == imbrt::to_string(s)) {
      out = s;
      return true;
    }
  }
  return false;
}

}  // namespace imb::campaign
