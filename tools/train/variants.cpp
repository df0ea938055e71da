// The variant table: which components each variant runs (docs/trainer.md, "Variants").
#include <stdexcept>

#include "tools/common/quoted_text.hpp"
#include "tools/train/train_config.hpp"

namespace imb::train {

namespace {
std::vector<Variant> all_variants() {
  // name, ve, sr, seb, pt, gate, rollouts, td3, per_real_step, matched, ensemble, error_sr
  return {
      {"ddpg", false, SrKind::none, false, false},
      {"mb-const", true, SrKind::constant, false, false},
      {"mb-var", true, SrKind::variable, false, false},
      {"mb-var-seb", true, SrKind::variable, true, false},
      {"imb", true, SrKind::variable, true, true},
      {"imb-gated", true, SrKind::variable, true, true, true},
      {"ddpg-gated", true, SrKind::none, false, false, true},
      {"ddpg-matched", false, SrKind::none, false, false, false, false, false, false, true},
      {"gated-mbpo", true, SrKind::none, false, false, true, true, true, true},
      {"gated-mbpo-nogate", true, SrKind::none, false, false, false, true, true, true},
      {"gated-mbpo-norollout", true, SrKind::none, false, false, true, false, true, true},
      {"gated-mbpo-notd3", true, SrKind::none, false, false, true, true, false, true},
      {"imb-ens", true, SrKind::variable, true, true, true, false, false, false, false, true},
      {"imb-gated-early", true, SrKind::variable, true, true, true, false, false, false, false, false, true},
  };
}
}  // namespace

const std::vector<std::string>& variant_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& v : all_variants()) n.push_back(v.name);
    return n;
  }();
  return names;
}

Variant variant_by_name(const std::string& name) {
  for (const auto& v : all_variants())
    if (v.name == name) return v;
  std::string list;
  for (const auto& n : variant_names()) list += (list.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown variant " + quoted_text(name) + " (expected one of " + list + ")");
}

}  // namespace imb::train
