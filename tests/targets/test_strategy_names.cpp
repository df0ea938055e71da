// The campaign's strategy names parse back to the strategy they name, and
// nothing else parses.
#include <gtest/gtest.h>

#include "tools/campaign/strategy_names.hpp"

namespace imb::campaign {
namespace {

TEST(StrategyNames, EveryNameParsesBackToItsStrategy) {
  for (int i = 0; i < imbrt::kStrategyCount; ++i) {
    const auto s = static_cast<imbrt::Strategy>(i);
    imbrt::Strategy parsed = s == imbrt::Strategy::ve_bridging ? imbrt::Strategy::hold_last : imbrt::Strategy::ve_bridging;
    ASSERT_TRUE(strategy_from_string(imbrt::to_string(s), parsed)) << imbrt::to_string(s);
    EXPECT_EQ(parsed, s);
  }
}

TEST(StrategyNames, UnknownNamesAreRefusedAndLeaveTheOutputAlone) {
  imbrt::Strategy out = imbrt::Strategy::zero_action;
  for (const char* name : {"", "ve_bridging", "VE-BRIDGING", "hold-last ", "unknown"})
    EXPECT_FALSE(strategy_from_string(name, out)) << '"' << name << '"';
  EXPECT_EQ(out, imbrt::Strategy::zero_action);
}

}  // namespace
}  // namespace imb::campaign
