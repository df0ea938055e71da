#pragma once
// Packet-link injectors between the sensor and the runtime: Bernoulli loss,
// Gilbert–Elliott burst loss, bit flips (which the frame CRC must catch),
// duplication, reordering (a frame held back behind the next one) and a
// constant delay of k periods (not counted as a fault: it is latency).
// Seeded, with a fixed number of draws per step. Generic over the frame; both
// targets fault encoded link frames (wire_frame.hpp): the in-process target's
// sensor samples, and host-in-the-loop's in either direction (targets/hil/).
#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <random>
#include <vector>

#include "targets/fault_host/fault_flags.hpp"
#include "targets/fault_host/scenario.hpp"
#include "targets/fault_host/wire_frame.hpp"

namespace imb::fault {

template <class Frame>
struct BasicLinkDelivery {
  std::vector<Frame> frames;  // in arrival order, this period
  std::uint32_t faults = 0;   // FaultBit set for this step's frame
};

// Frame: a copyable byte container with size() and operator[] (std::byte).
template <class Frame>
class BasicLinkInjector {
 public:
  BasicLinkInjector(const LinkFaults& cfg, std::uint64_t seed) : cfg_(cfg), rng_(seed) {}

  // `frame` is this period's frame, if the sender sent one.
  BasicLinkDelivery<Frame> transmit(const std::optional<Frame>& frame) {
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

    BasicLinkDelivery<Frame> d;
    std::optional<Frame> previous_held = held_;
    held_.reset();
    if (frame && frame->size() > 0) {
      const double loss = cfg_.gilbert_elliott ? (bad_ ? cfg_.ge_loss_bad : cfg_.ge_loss_good) : 0.0;
      const bool lost = u_loss < cfg_.loss_probability || u_loss < loss;
      if (lost) {
        d.faults |= kFrameLost;
      } else {
        Frame f = *frame;
        if (u_flip < cfg_.bit_flip_probability) {
          for (int i = 0; i < cfg_.bit_flips && i < 32; ++i) {
            const std::uint64_t bit = bit_draws[i] % (f.size() * 8);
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
    if (cfg_.delay_periods > 0) {  // constant latency: what left now arrives delay_periods transmits later
      delay_line_.push_back(std::move(d.frames));
      d.frames.clear();
      if (static_cast<int>(delay_line_.size()) > cfg_.delay_periods) {
        d.frames = std::move(delay_line_.front());
        delay_line_.pop_front();
      }
    }
    return d;
  }
  bool in_bad_state() const { return bad_; }

 private:
  LinkFaults cfg_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  bool bad_ = false;  // Gilbert–Elliott channel state
  std::optional<Frame> held_;
  std::deque<std::vector<Frame>> delay_line_;  // the last delay_periods periods' deliveries, oldest first
};

using LinkDelivery = BasicLinkDelivery<WireFrame>;
using LinkInjector = BasicLinkInjector<WireFrame>;
extern template class BasicLinkInjector<WireFrame>;

}  // namespace imb::fault
