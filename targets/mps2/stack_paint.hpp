#pragma once
// Stack painting: the free RAM between the end of .bss and the live stack is
// filled with a pattern; the deepest word no longer holding it marks the
// high-water mark. Measures what the code really used, to check the static
// worst case (scripts/stack_worst_case.py) against.
#include <cstdint>

extern "C" std::uint32_t _bss_end, _stack_top;

namespace mps2 {

inline constexpr std::uint32_t kStackPaint = 0xC5C5C5C5u;

inline std::uint32_t* stack_pointer() {
  std::uint32_t* sp;
  asm volatile("mov %0, sp" : "=r"(sp));
  return sp;
}

// Paints from the end of .bss up to just below the caller's frame (the
// margin covers this function's own frame). Safe to call again later: it
// only paints what lies below the current stack pointer.
__attribute__((noinline)) inline void paint_stack() {
  std::uint32_t* const limit = stack_pointer() - 16;
  for (std::uint32_t* p = &_bss_end; p < limit; ++p) *p = kStackPaint;
}

// Bytes of stack used so far, from the top of RAM to the deepest word touched.
inline std::uint32_t stack_high_water() {
  const std::uint32_t* p = &_bss_end;
  while (p < &_stack_top && *p == kStackPaint) ++p;
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(&_stack_top) -
                                    reinterpret_cast<std::uintptr_t>(p));
}

}  // namespace mps2
