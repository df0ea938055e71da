#pragma once
// Ground truth of what was injected at a step, as a bit set, so the episode
// can compare it with what the runtime detected.
#include <cstdint>

namespace imb::fault {

enum FaultBit : std::uint32_t {
  kDropout = 1u << 0,
  kBurst = 1u << 1,
  kBlackout = 1u << 2,
  kStuck = 1u << 3,
  kBias = 1u << 4,
  kNoise = 1u << 5,
  kNonFinite = 1u << 6,
  kLate = 1u << 7,
  kFrameLost = 1u << 8,
  kBitFlip = 1u << 9,
  kDuplicate = 1u << 10,
  kReorder = 1u << 11,
  kActuatorLost = 1u << 12,
};

// Faults a validating runtime can in principle notice. Bias and noise are
// detectable only when large compared with the residual bound; they are
// counted separately (injected, and detected when the runtime flags them).
inline constexpr std::uint32_t kSensorPathFaults = 0x0FFFu;

}  // namespace imb::fault
