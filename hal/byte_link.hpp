#pragma once
// A byte-stream link (a UART, a socket): the link protocol's decoder takes
// one byte at a time (core/link/link_receiver.hpp), so a port needs no frame
// buffer of its own. read() never blocks; write() may wait for the line.
#include <concepts>
#include <cstddef>
#include <span>

namespace imbrt::hal {

template <class L>
concept ByteLink = requires(L& l, std::byte& in, std::span<const std::byte> out) {
  { l.read(in) } -> std::same_as<bool>;    // true: one byte was received into `in`
  { l.write(out) } -> std::same_as<bool>;  // true: every byte was handed to the line
};

}  // namespace imbrt::hal
