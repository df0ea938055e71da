#pragma once
// The ARM CMSDK APB UART of QEMU's mps2 boards (an385/an386: UART0 at
// 0x40004000, the first -serial chardev), polled. Registers per the CMSDK
// TRM and QEMU's hw/char/cmsdk-apb-uart.c: DATA 0x00, STATE 0x04 (bit 0 TX
// full, bit 1 RX full, bits 2/3 TX/RX overrun, write 1 to clear), CTRL 0x08
// (bit 0 TX enable, bit 1 RX enable), BAUDDIV 0x10 (at least 16, or QEMU
// refuses to transmit). One byte of buffer each way: QEMU delivers the next
// received byte only once DATA was read, so nothing is lost to polling.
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
    reg(kBauddiv) = kPclkHz / baud;
    reg(kState) = kTxOverrun | kRxOverrun;
    reg(kCtrl) = kTxEnable | kRxEnable;
  }

  bool read(std::byte& out) {
    if ((reg(kState) & kRxFull) == 0) return false;
    out = static_cast<std::byte>(reg(kData) & 0xFFu);
    return true;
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
  static constexpr std::uintptr_t kData = 0x00, kState = 0x04, kCtrl = 0x08, kBauddiv = 0x10;
  static constexpr std::uint32_t kTxFull = 1u << 0, kRxFull = 1u << 1, kTxOverrun = 1u << 2, kRxOverrun = 1u << 3;
  static constexpr std::uint32_t kTxEnable = 1u << 0, kRxEnable = 1u << 1;

  volatile std::uint32_t& reg(std::uintptr_t offset) const {
    return *reinterpret_cast<volatile std::uint32_t*>(base_ + offset);
  }

  std::uintptr_t base_;
};

static_assert(imbrt::hal::ByteLink<CmsdkUart>);

}  // namespace mps2
