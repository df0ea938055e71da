#pragma once
// imb ve fit LOG.csv OUT --base BLOB: a VE fitted from a logged system's
// transitions instead of a simulator (docs/onnx.md, "A VE from a log").
//
// The log is CSV, one transition a row: the plant's state channels, the
// applied action in [-1, 1], then the next state (header: x,…,action,
// next_x,…). A row continues the previous one when its state is the previous
// row's next state; a dropped sample is a missing row, which starts a new
// run. Blocks of rows are held out by a hash of their index (the trainer's
// held_out_step), never trained on, and split again into validation (when to
// stop, which member) and calibration (the ensemble's disagreement, the blob's
// VE error bound (ve_bound.hpp), the reported one-step and k-step errors, all
// through core's compiled model). Each member is the trainer's VE network
// (virtual_env.hpp) with the normalisation measured on the training rows,
// its Adam step size annealed, kept at its best validation k-step error; the
// best member goes into the blob (ve_fit_data.hpp has the data side).
#include <cstdint>
#include <string>
#include <vector>

namespace imb::train {

struct VeFitOptions {
  std::string log, out;
  std::string base;     // the blob whose actor and fallback the VE joins (imported or trained)
  std::string compare;  // a blob whose VE is reported on the same held-out rows ("": none)
  std::string plant;    // the plant the base must be for ("": the base's plant_id)
  int members = 5;
  int steps = 20000;  // Adam steps per member
  int batch = 256;
  double lr_min = 1e-5;  // the step size anneals (cosine) from the VE's 1e-3 to this
  int check_every = 1000;  // Adam steps between validation checks (the best check is kept)
  int select_horizon = 25;  // k of the validation k-step error that stops and chooses
  double heldout_share = 0.2;  // half validation, half calibration
  int block_rows = 200;  // rows held out together, so k-step windows fit inside
  std::vector<int> horizons{10, 25, 50};  // k of the reported k-step errors
  std::uint64_t seed = 1;
};

int run_ve_fit(const VeFitOptions& opt);

}  // namespace imb::train
