#pragma once
// Test helpers for core/link/: byte vectors, feeding a receiver, and frames
// built by hand (so that a test can break any field of one).
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/base/crc32.hpp"
#include "core/link/link_receiver.hpp"
#include "core/link/link_sender.hpp"
#include "core/link/messages.hpp"

namespace link_test {

using Bytes = std::vector<std::byte>;
using namespace imbrt::link;

inline Bytes bytes(std::initializer_list<int> v) {
  Bytes b;
  for (int x : v) b.push_back(static_cast<std::byte>(x));
  return b;
}

// The encoded frame (delimiter included) of `m`, as `sender`'s next frame.
template <class M>
Bytes encoded(LinkSender& sender, const M& m) {
  EncodedFrame out{};
  const std::size_t n = encode_message(sender, m, out);
  return Bytes(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(n));
}

// A raw (unencoded) frame: header + payload + CRC; `break_crc` flips the CRC.
inline Bytes raw_frame(std::uint8_t version, std::uint8_t type, std::uint16_t seq, std::uint32_t session,
                       const Bytes& payload, bool break_crc = false) {
  Bytes f(kHeaderBytes + payload.size() + kCrcBytes);
  f[0] = static_cast<std::byte>(version);
  f[1] = static_cast<std::byte>(type);
  imbrt::le::put_u16(f, 2, seq);
  imbrt::le::put_u32(f, 4, session);
  for (std::size_t i = 0; i < payload.size(); ++i) f[kHeaderBytes + i] = payload[i];
  const std::uint32_t crc = imbrt::crc32(std::span<const std::byte>(f.data(), f.size() - kCrcBytes));
  imbrt::le::put_u32(f, f.size() - kCrcBytes, break_crc ? ~crc : crc);
  return f;
}

inline Bytes cobs(const Bytes& raw) {
  Bytes out(max_encoded_bytes(raw.size()));
  out.resize(cobs_encode(raw, out));
  return out;
}

struct Fed {
  std::vector<LinkEvent> events;     // every non-`none` event, in order
  std::vector<DropReason> drops;     // the reason of each `dropped`
  std::vector<MsgType> accepted;     // the type of each accepted frame (frame / session_opened / announced)
};

inline Fed feed(LinkReceiver& rx, const Bytes& b) {
  Fed f;
  for (std::byte x : b) {
    const LinkEvent e = rx.push(x);
    if (e == LinkEvent::none) continue;
    f.events.push_back(e);
    if (e == LinkEvent::dropped) {
      f.drops.push_back(rx.last_drop());
    } else {
      f.accepted.push_back(rx.frame().header.type);
    }
  }
  return f;
}

inline Bytes concat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const Bytes& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

inline HelloMsg host_hello() {
  HelloMsg h;
  h.role = Role::host;
  return h;
}

inline HelloMsg device_hello() {
  HelloMsg h;
  h.role = Role::device;
  h.number_type = 0;
  return h;
}

}  // namespace link_test
