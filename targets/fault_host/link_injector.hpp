#pragma once
// Packet-link injectors between the sensor and the runtime: Bernoulli loss,
// Gilbert–Elliott burst loss, bit flips (which the frame CRC must catch),
// duplication and reordering (a frame held back behind the next one).
// Seeded, with a fixed number of draws per step.
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "core/plants/cartpole/runtime.hpp"
#include "targets/fault_host/scenario.hpp"

namespace imb::fault {

struct LinkDelivery {
  std::vector<imbrt::cartpole::SensorFrameBytes> frames;  // in arrival order, this period
  std::uint32_t faults = 0;                     // FaultBit set for this step's frame
};

class LinkInjector {
 public:
  LinkInjector(const LinkFaults& cfg, std::uint64_t seed);
  // `frame` is this period's frame, if the sensor sent one.
  LinkDelivery transmit(const std::optional<imbrt::cartpole::SensorFrameBytes>& frame);
  bool in_bad_state() const { return bad_; }

 private:
  LinkFaults cfg_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  bool bad_ = false;  // Gilbert–Elliott channel state
  std::optional<imbrt::cartpole::SensorFrameBytes> held_;
};

}  // namespace imb::fault
