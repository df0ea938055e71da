#pragma once
// imb ve choose BLOB --out OUT: the better of two predictors for bridging
// (docs/failsafe.md, "The linearised plant as the VE"): BLOB's own VE or the
// plant's linearisation written as a VE (ve_linearise.hpp), whichever has the
// lower open-loop error at the blob's bridging horizon on held-out rollouts —
// `imb ve log`'s simulation under BLOB's actor (noise-free, no gaps), rows neither
// VE was fitted on — measured through core as the target runs it (with
// --fixed16, each candidate quantised as `imb blob quantize` does by default).
// OUT is BLOB itself (byte for byte) when its VE wins; else BLOB with the
// linear VE, its provenance saying so. A plant without a linearisation keeps
// its VE, saying why.
#include <cstdint>
#include <string>

namespace imb::train {

struct VeChooseOptions {
  std::string blob, out;
  std::string plant;      // --plant: the plant BLOB must be for; empty: its plant_id
  int horizon = 0;        // k of the compared k-step error; 0: the blob's bridge_horizon_steps
  int rows = 20000;       // rollout transitions
  bool fixed16 = false;   // compare the candidates as Fixed16 (each quantised with the defaults)
  std::uint64_t seed = 101;  // of the rollouts (resets and exploration)
};

int run_ve_choose(const VeChooseOptions& opt);

}  // namespace imb::train
