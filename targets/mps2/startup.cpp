// Reset handler and vector table for QEMU's mps2 boards (Cortex-M3/M4).
// Copies .data, clears .bss, enables the FPU when there is one, runs static
// constructors, then main(); paints the free stack; every fault exits QEMU with a distinctive code.
#include <cstdint>

#include "targets/mps2/semihosting.hpp"
#include "targets/mps2/stack_paint.hpp"

extern "C" {
extern std::uint32_t _data_load, _data_start, _data_end, _bss_start, _bss_end, _stack_top;
extern void (*__preinit_array_start[])();
extern void (*__preinit_array_end[])();
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
int main();
void* __dso_handle = nullptr;
void _init() {}
void _fini() {}
}

namespace {
constexpr int kFaultExitCode = 0x7F;

[[noreturn]] void fault_handler() {
  mps2::write("FAULT: hard fault or unexpected exception\n");
  mps2::exit(kFaultExitCode);
}
}  // namespace

extern "C" [[noreturn]] void reset_handler() {
  std::uint32_t* src = &_data_load;
  for (std::uint32_t* dst = &_data_start; dst < &_data_end;) *dst++ = *src++;
  for (std::uint32_t* dst = &_bss_start; dst < &_bss_end;) *dst++ = 0;
  mps2::paint_stack();  // so that firmware can measure its stack high-water mark
#if defined(__ARM_FP)
  // CPACR: full access to CP10/CP11, before the first floating-point instruction.
  *reinterpret_cast<volatile std::uint32_t*>(0xE000ED88) |= (0xFu << 20);
  asm volatile("dsb\n isb" ::: "memory");
#endif
  for (auto* f = __preinit_array_start; f < __preinit_array_end; ++f) (*f)();
  for (auto* f = __init_array_start; f < __init_array_end; ++f) (*f)();
  mps2::exit(main());
}

using Handler = void (*)();
extern "C" __attribute__((section(".vectors"), used)) const Handler vector_table[16] = {
    reinterpret_cast<Handler>(&_stack_top),
    reset_handler,
    fault_handler,  // NMI
    fault_handler,  // HardFault
    fault_handler,  // MemManage
    fault_handler,  // BusFault
    fault_handler,  // UsageFault
    nullptr, nullptr, nullptr, nullptr,
    fault_handler,  // SVCall
    fault_handler,  // DebugMon
    nullptr,
    fault_handler,  // PendSV
    fault_handler,  // SysTick
};
