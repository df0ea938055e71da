#pragma once
// One encoded link frame (docs/link-protocol.md), both delimiters included:
// what the link injectors fault, in the in-process target and host-in-the-loop
// alike, so both feed the same bytes to the same decoder.
#include <cstddef>
#include <vector>

#include "core/link/link_sender.hpp"
#include "core/link/messages.hpp"

namespace imb::fault {

using WireFrame = std::vector<std::byte>;

template <class Message>
WireFrame encode_wire_frame(imbrt::link::LinkSender& sender, const Message& m) {
  imbrt::link::EncodedFrame out;
  const std::size_t n = imbrt::link::encode_message(sender, m, out);
  return WireFrame(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(n));
}

}  // namespace imb::fault
