#pragma once
// The run folder's vocabulary, owned here once: `imb train` writes it
// (tools/train/run_output.hpp) and the experiment harness reads it
// (tools/experiments/run_folder.hpp).
#include <optional>
#include <string>
#include <vector>
#include <string_view>

namespace imb::train {

// The header episodes.csv starts with, exactly.
inline constexpr const char* kEpisodesHeader =
    "episode,kind,real_index,steps,reward,avg40_real,sr,pt_mode,ve_loss,real_steps_total,wall_s";

inline constexpr const char* kGateHeader =
    "real_index,deployed_generation,gate_learner,gate_deployed,deployed_learner,restored_best,"
    "ve_heldout,model_share,updates";
// Appended to kGateHeader when the run holds out a validation split (ensemble
// variants with ve.validation_share > 0): the members' mean loss (7) on it, and
// each member's, separated by ';'. Without a split the file is as before.
inline constexpr const char* kGateValidationColumns = ",ve_val_error,ve_val_error_members";

// summary.json "final_eval": the end-of-run test of one exported blob,
// noise-free episodes on the plant.
struct BlobEval {
  std::string file;
  int episodes = 0, balanced = 0;
  double mean_steps = 0, worst_abs_theta = 0, rms_theta = 0, worst_abs_x = 0;
  bool passed = false;
  std::vector<float> ve_bound;  // the blob's calibrated VE bound (empty: none)
};

// The performance threshold's state (episodes.csv column pt_mode).
enum class PtMode { off, armed, ve_training };

inline const char* to_string(PtMode m) {
  switch (m) {
    case PtMode::off: return "off";
    case PtMode::armed: return "armed";
    case PtMode::ve_training: return "ve_training";
  }
  return "?";
}

// The inverse of to_string; empty for any other text.
inline std::optional<PtMode> pt_mode_from_string(std::string_view text) {
  for (const PtMode m : {PtMode::off, PtMode::armed, PtMode::ve_training})
    if (text == to_string(m)) return m;
  return std::nullopt;
}

}  // namespace imb::train
