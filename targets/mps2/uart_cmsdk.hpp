#pragma once
// The ARM CMSDK APB UART of QEMU's mps2 boards (an385/an386: UART0 at
// 0x40004000, the first -serial chardev), polled. Registers per the CMSDK
// TRM and QEMU's hw/char/cmsdk-apb-uart.c: DATA 0x00, STATE 0x04 (bit 0 TX
// full, bit 1 RX full, bits 2/3 TX/RX overrun, write 1 to clear), CTRL 0x08
// (bit 0 TX enable, bit 1 RX enable), BAUDDIV 0x10 (at least 16, or QEMU
// refuses to transmit), INTSTATUS/INTCLEAR 0x0C (bit 1 RX). One byte of
// buffer each way: QEMU delivers the next received byte only once DATA was
// read, so nothing is lost to polling. Between bytes the core can sleep
// (wait_for_byte): the RX interrupt (QEMU's mps2: UART0 RX is external IRQ 0)
// is enabled in the UART and the NVIC but masked by PRIMASK, so it only
// wakes the core from WFI and no handler ever runs.
#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/byte_link.hpp"

namespace mps2 {

class CmsdkUart {
 public:
  static constexpr std::uintptr_t kUart0 = 0x40004000u;
  static constexpr std::uint32_t kPclkHz = 25000000u;  // mps2 peripheral clock

  explicit CmsdkUart(std::uintptr_t base = kUart0) : base_(base) {}

  void init(std::uint32_t baud) {
    __asm volatile("cpsid i" ::: "memory");  // the RX interrupt wakes WFI; it is never taken
    reg(kBauddiv) = kPclkHz / baud;
    reg(kState) = kTxOverrun | kRxOverrun;
    reg(kIntClear) = kRxInt;
    reg(kCtrl) = kTxEnable | kRxEnable | kRxIntEnable;
    nvic(kNvicIser0) = kRxIrqBit;
  }

  bool read(std::byte& out) {
    if ((reg(kState) & kRxFull) == 0) return false;
    out = static_cast<std::byte>(reg(kData) & 0xFFu);
    reg(kIntClear) = kRxInt;      // DATA read: the UART's RX line goes low ...
    nvic(kNvicIcpr0) = kRxIrqBit;  // ... and the NVIC forgets it (a byte arriving now sets both again)
    return true;
  }

  // Sleeps until a byte is waiting (at once if one is). A byte that arrives
  // after the check leaves the interrupt pending, and WFI does not sleep on a
  // pending interrupt, so no byte is slept through.
  void wait_for_byte() const {
    if ((reg(kState) & kRxFull) != 0) return;
    __asm volatile("wfi" ::: "memory");
  }

  bool write(std::span<const std::byte> bytes) {
    for (const std::byte b : bytes) {
      while ((reg(kState) & kTxFull) != 0) {
      }
      reg(kData) = static_cast<std::uint32_t>(b);
    }
    return true;
  }

  bool rx_overrun() const { return (reg(kState) & kRxOverrun) != 0; }

 private:
  static constexpr std::uintptr_t kData = 0x00, kState = 0x04, kCtrl = 0x08, kIntClear = 0x0C, kBauddiv = 0x10;
  static constexpr std::uint32_t kTxFull = 1u << 0, kRxFull = 1u << 1, kTxOverrun = 1u << 2, kRxOverrun = 1u << 3;
  static constexpr std::uint32_t kTxEnable = 1u << 0, kRxEnable = 1u << 1, kRxIntEnable = 1u << 3;
  static constexpr std::uint32_t kRxInt = 1u << 1;
  static constexpr std::uintptr_t kNvicIser0 = 0xE000E100u, kNvicIcpr0 = 0xE000E280u;
  static constexpr std::uint32_t kRxIrqBit = 1u << 0;  // UART0 RX: external IRQ 0

  static volatile std::uint32_t& nvic(std::uintptr_t address) {
    return *reinterpret_cast<volatile std::uint32_t*>(address);
  }

  volatile std::uint32_t& reg(std::uintptr_t offset) const {
    return *reinterpret_cast<volatile std::uint32_t*>(base_ + offset);
  }

  std::uintptr_t base_;
};

static_assert(imbrt::hal::ByteLink<CmsdkUart>);

}  // namespace mps2
