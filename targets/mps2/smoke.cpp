// Proves the bare-metal image itself works: startup, FPU enable, .data/.bss,
// semihosting text and exit code, before any imbrt code is involved.
#include "targets/mps2/semihosting.hpp"

namespace {
int initialised = 41;  // .data must be copied from flash
int zeroed;            // .bss must be cleared
volatile float operand = 1.5f;
}  // namespace

int main() {
  const float product = operand * 2.0f;  // faults if the FPU was not enabled
  if (initialised != 41 || zeroed != 0 || product != 3.0f) {
    mps2::write("smoke: startup state wrong\n");
    return 1;
  }
  mps2::write("smoke: ok\n");
  return 0;
}
