#pragma once
// The Cortex-M SysTick as a stopwatch for the measurement firmwares: it counts
// processor clocks down from 2^24 - 1, which QEMU's -icount turns into
// instructions (scripts/bench_deploy.sh, scripts/bearssl_size_test.sh).
#include <cstdint>

#include "targets/mps2/semihosting.hpp"

namespace mps2 {

inline volatile std::uint32_t* const kSystCsr = reinterpret_cast<volatile std::uint32_t*>(0xE000E010);
inline volatile std::uint32_t* const kSystRvr = reinterpret_cast<volatile std::uint32_t*>(0xE000E014);
inline volatile std::uint32_t* const kSystCvr = reinterpret_cast<volatile std::uint32_t*>(0xE000E018);

// Ticks one call of f takes; f must take fewer than 2^24 ticks (no wrap count).
template <class F>
std::uint32_t ticks_for(F&& f) {
  *kSystRvr = 0x00FFFFFF;
  *kSystCvr = 0;
  *kSystCsr = 0x5;  // enable, processor clock, no interrupt
  const std::uint32_t start = *kSystCvr;
  f();
  return (start - *kSystCvr) & 0x00FFFFFF;
}

// One "name,ticks" line on the semihosting console.
inline void report_ticks(const char* name, std::uint32_t ticks) {
  write(name);
  write(",");
  write_int(ticks);
  write("\n");
}

}  // namespace mps2
