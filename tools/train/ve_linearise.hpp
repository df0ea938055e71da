#pragma once
// imb ve linearise BLOB --out OUT: BLOB with its VE replaced by the plant's
// linearisation at its operating point (tools/plants/observation_model.hpp),
// written as a network of the VE's own shape, so the firmware, the blob
// layout and the control step are unchanged (docs/failsafe.md, "The
// linearised plant as the VE").
//
// The network, for the VE's normalisation z = (p − offset) · scale of its
// input p = (s, a): the first layer's units 2i and 2i+1 are relu(z_i) and
// relu(−z_i), every further hidden layer passes them through (relu of a
// non-negative value is itself), the output layer computes W (relu(z) −
// relu(−z)) + b = W z + b, the model's A s + B a + c (minus s when the VE
// is residual) in the VE's output scaling. Multiplying by 1 and adding exact
// zeros is exact in float, so the float VE is the model up to rounding.
#include <string>

#include "tools/blob/host_blob.hpp"
#include "tools/plants/observation_model.hpp"

namespace imb::train {

struct VeLineariseOptions {
  std::string blob, out;
  std::string plant;  // --plant: the plant BLOB must be for; empty: its plant_id
};

int run_ve_linearise(const VeLineariseOptions& opt);

// `ve` with the same shape and normalisation, computing `model`. Throws
// std::runtime_error naming `file` when the shape cannot carry it (a hidden
// layer narrower than 2 × inputs, or not relu; an output layer that is not
// identity; a zero input or output scale; dimensions not the model's).
HostNetwork linear_ve_network(const HostNetwork& ve, const plants::ObservationModel& model, const std::string& file);

// The plant's model (by the blob's plant_id, --plant semantics) and `blob`
// (float32, with a VE) with that VE replaced, its bound dropped (it described
// the replaced VE) and its provenance extended. Throws naming `file`.
plants::ObservationModel plant_observation_model(const HostBlob& blob, const std::string& file,
                                                 const std::string& requested_plant);
HostBlob linearised_blob(HostBlob blob, const plants::ObservationModel& model, const std::string& file);

}  // namespace imb::train
