#pragma once
// imb ve fit LOG.csv OUT --base BLOB: a VE fitted from a logged system's
// transitions instead of a simulator (docs/onnx.md, "A VE from a log").
//
// The log is CSV, one transition a row: the plant's state channels, the
// applied action in [-1, 1], then the next state (header: x,…,action,
// next_x,…). A row continues the previous one when its state is the previous
// row's next state; a dropped sample is a missing row, which starts a new
// run. Blocks of rows are held out by a hash of their index (the trainer's
// held_out_step), never trained on: they calibrate the ensemble's
// disagreement, give the blob's VE error bound (ve_bound.hpp) and the
// reported one-step and k-step errors, all through core's compiled model.
// Training is tools/train's own VE ensemble (ve_ensemble.hpp) with the
// normalisation measured on the training rows.
#include <cstdint>
#include <string>

namespace imb::train {

struct VeFitOptions {
  std::string log, out;
  std::string base;  // the blob whose actor and fallback the VE joins (imported or trained)
  int members = 5;
  int steps = 4000;  // Adam steps per member
  int batch = 256;
  double heldout_share = 0.1;
  int block_rows = 200;  // rows held out together, so k-step windows fit inside
  int horizon = 10;      // k of the k-step error
  std::uint64_t seed = 1;
};

int run_ve_fit(const VeFitOptions& opt);

}  // namespace imb::train
