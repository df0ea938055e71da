#include "targets/fault_host/link_injector.hpp"

#include <array>

#include "targets/fault_host/fault_flags.hpp"

namespace imb::fault {

LinkInjector::LinkInjector(const LinkFaults& cfg, std::uint64_t seed) : cfg_(cfg), rng_(seed) {}

LinkDelivery LinkInjector::transmit(const std::optional<imbrt::cartpole::SensorFrameBytes>& frame) {
  // Fixed draw order: GE transition, loss, flip, duplicate, reorder, then the flipped bit positions.
  const double u_transition = uniform_(rng_);
  const double u_loss = uniform_(rng_);
  const double u_flip = uniform_(rng_);
  const double u_dup = uniform_(rng_);
  const double u_reorder = uniform_(rng_);
  std::array<std::uint64_t, 32> bit_draws{};
  for (int i = 0; i < cfg_.bit_flips && i < 32; ++i) bit_draws[i] = rng_();

  if (cfg_.gilbert_elliott) {
    bad_ = bad_ ? !(u_transition < cfg_.ge_p_bad_to_good) : (u_transition < cfg_.ge_p_good_to_bad);
  }

  LinkDelivery d;
  std::optional<imbrt::cartpole::SensorFrameBytes> previous_held = held_;
  held_.reset();
  if (frame) {
    const double loss = cfg_.gilbert_elliott ? (bad_ ? cfg_.ge_loss_bad : cfg_.ge_loss_good) : 0.0;
    const bool lost = u_loss < cfg_.loss_probability || u_loss < loss;
    if (lost) {
      d.faults |= kFrameLost;
    } else {
      imbrt::cartpole::SensorFrameBytes f = *frame;
      if (u_flip < cfg_.bit_flip_probability) {
        for (int i = 0; i < cfg_.bit_flips && i < 32; ++i) {
          const std::uint64_t bit = bit_draws[i] % (imbrt::cartpole::kSensorFrameBytes * 8);
          f[bit / 8] ^= static_cast<std::byte>(1u << (bit % 8));
        }
        d.faults |= kBitFlip;
      }
      if (u_reorder < cfg_.reorder_probability && !previous_held) {
        held_ = f;  // overtaken by the next frame
        d.faults |= kReorder;
      } else {
        d.frames.push_back(f);
        if (u_dup < cfg_.duplicate_probability) {
          d.frames.push_back(f);
          d.faults |= kDuplicate;
        }
      }
    }
  }
  if (previous_held) d.frames.push_back(*previous_held);  // arrives after the newer frame
  return d;
}

}  // namespace imb::fault
