#include "targets/fault_host/episode.hpp"
#include "targets/fault_host/lockstep.hpp"

namespace imb::fault {

// splitmix64 over (seed, stream): well-mixed, cheap, and stable across platforms.
std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ull + (stream + 1) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

void push_trace(std::vector<TracePoint>& trace, int step, std::span<const double> truth, std::span<const float> estimate,
                std::uint32_t faults, imbrt::Mode mode, imbrt::Verdict verdict, float command) {
  TracePoint t;
  t.step = step;
  t.truth.assign(truth.begin(), truth.end());
  t.estimate.assign(estimate.begin(), estimate.end());
  t.faults = faults;
  t.mode = mode;
  t.verdict = verdict;
  t.command = command;
  trace.push_back(std::move(t));
}

}  // namespace imb::fault
