#pragma once
// A byte/frame link (UART, CAN, radio): sends whole frames and receives at
// most one frame per call. Integrity (CRC) and ordering (sequence numbers)
// are checked by the runtime's frame receiver, not trusted from the link.
#include <concepts>
#include <cstddef>
#include <span>

namespace imbrt::hal {

template <class L>
concept FrameLink = requires(L& l, std::span<const std::byte> out, std::span<std::byte> in) {
  { l.send(out) } -> std::same_as<bool>;
  // Returns the number of bytes of the frame written into `in`; 0 when none arrived.
  { l.receive(in) } -> std::same_as<std::size_t>;
};

}  // namespace imbrt::hal
