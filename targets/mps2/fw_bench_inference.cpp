// Instructions per forward pass on the microcontroller, counted with SysTick
// under QEMU's -icount (deterministic: one instruction = 2^shift ns of
// virtual time; SysTick ticks at 25 MHz on mps2). scripts/bench_embedded.sh
// runs it and turns the tick counts into instructions.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "blob_fixed.h"
#include "blob_float.h"
#include "core/blob/blob_reader.hpp"
#include "core/blob/load_network.hpp"
#include "core/plants/cartpole/profile.hpp"
#include "targets/mps2/semihosting.hpp"

namespace {

using imbrt::Fixed16;
using imbrt::Role;

volatile std::uint32_t* const kSystCsr = reinterpret_cast<volatile std::uint32_t*>(0xE000E010);
volatile std::uint32_t* const kSystRvr = reinterpret_cast<volatile std::uint32_t*>(0xE000E014);
volatile std::uint32_t* const kSystCvr = reinterpret_cast<volatile std::uint32_t*>(0xE000E018);
constexpr int kCalls = 4;  // -icount is exact; 4 calls of M3 soft-float fit SysTick at shift=8

void systick_start() {
  *kSystRvr = 0x00FFFFFF;
  *kSystCvr = 0;
  *kSystCsr = 0x5;  // enable, processor clock, no interrupt
}
std::uint32_t systick_now() { return *kSystCvr; }  // counts down

template <class F>
std::uint32_t ticks_for(F&& f) {
  const std::uint32_t start = systick_now();
  for (int i = 0; i < kCalls; ++i) f();
  return (start - systick_now()) & 0x00FFFFFF;
}

void report(const char* name, std::uint32_t ticks) {
  mps2::write(name);
  mps2::write(",");
  mps2::write_int(ticks);
  mps2::write(",");
  mps2::write_int(kCalls);
  mps2::write("\n");
}

template <class... Models>
bool load(const unsigned char* data, unsigned int len, imbrt::LoadTarget<Models>... targets) {
  imbrt::BlobSummary summary;
  const std::span<const std::byte> bytes{reinterpret_cast<const std::byte*>(data), len};
  return imbrt::validate_blob(bytes, summary) == imbrt::Status::ok &&
         imbrt::load_networks(bytes, summary, targets...) == imbrt::Status::ok;
}

// What the firmware runs: weights read in place from the blobs in flash.
imbrt::CartpoleActor<float, imbrt::DenseViewT> actor_f;
imbrt::CartpoleVe<float, imbrt::DenseViewT> ve_f;
imbrt::CartpoleActor<Fixed16, imbrt::DenseViewT> actor_q;
imbrt::CartpoleVe<Fixed16, imbrt::DenseViewT> ve_q;
std::array<float, 4> state{0.1f, -0.2f, 0.03f, 0.1f};
std::array<float, 5> state_action{0.1f, -0.2f, 0.03f, 0.1f, 0.5f};
volatile float sink;

}  // namespace

int main() {
  if (!load(blob_float, blob_float_len, imbrt::LoadTarget{Role::actor, actor_f}, imbrt::LoadTarget{Role::ve, ve_f}) ||
      !load(blob_fixed, blob_fixed_len, imbrt::LoadTarget{Role::actor, actor_q}, imbrt::LoadTarget{Role::ve, ve_q})) {
    mps2::write("bench: blobs failed to load\n");
    return 1;
  }
  systick_start();
  std::array<float, 1> a{};
  std::array<float, 4> s{};
  report("baseline", ticks_for([&] { sink = state[0]; }));
  report("actor_float", ticks_for([&] { actor_f.forward(state, a); sink = a[0]; }));
  report("actor_fixed", ticks_for([&] { actor_q.forward(state, a); sink = a[0]; }));
  report("ve_float", ticks_for([&] { ve_f.forward(state_action, s); sink = s[0]; }));
  report("ve_fixed", ticks_for([&] { ve_q.forward(state_action, s); sink = s[0]; }));
  return 0;
}
