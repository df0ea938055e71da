#pragma once
// Minimal ARM semihosting: text out and exit with a status, nothing else.
// Deliberately not newlib's rdimon: its startup mallocs, and the firmware
// must link without _sbrk to prove that nothing uses a heap.
#include <cstdint>

namespace mps2 {

inline int semihost_call(int op, const void* arg) {
  register int r0 asm("r0") = op;
  register const void* r1 asm("r1") = arg;
  asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

inline void write(const char* text) { semihost_call(0x04, text); }  // SYS_WRITE0

[[noreturn]] inline void exit(int code) {
  // SYS_EXIT_EXTENDED with ADP_Stopped_ApplicationExit: QEMU exits with `code`.
  const std::uint32_t block[2] = {0x20026u, static_cast<std::uint32_t>(code)};
  semihost_call(0x20, block);
  for (;;) {
  }
}

// Formats an integer without printf (printf would pull in the heap).
inline void write_int(long long value) {
  char buf[24];
  int i = 23;
  buf[i] = '\0';
  const bool negative = value < 0;
  unsigned long long v = negative ? 0ull - static_cast<unsigned long long>(value)
                                  : static_cast<unsigned long long>(value);
  do {
    buf[--i] = static_cast<char>('0' + v % 10);
    v /= 10;
  } while (v != 0);
  if (negative) buf[--i] = '-';
  write(&buf[i]);
}

}  // namespace mps2
