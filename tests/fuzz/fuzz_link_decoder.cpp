// libFuzzer target: the link receiver (core/link/link_receiver.hpp) on either
// side over an arbitrary byte stream, mixed with well-sealed frames of
// fuzzer-chosen type, sequence, session and payload (so that the session and
// sequence rules are reached, not only the CRC) and, on the host, sessions
// opened at fuzzer-chosen moments. Invariants, after every byte:
//   - the counters add up: frames_seen = accepted + Σ dropped;
//   - an accepted frame has a known type the peer sends, a payload of its
//     type's length that decodes, and fits kMaxFrameBytes;
//   - no accepted replay: within one session epoch (between two session
//     openings) accepted sequence numbers strictly increase, and every
//     accepted frame but a device's announcement carries the current session.
#include <fuzzer/FuzzedDataProvider.h>

#include <cstdlib>
#include <vector>

#include "core/link/link_receiver.hpp"
#include "core/link/link_sender.hpp"
#include "core/link/messages.hpp"

namespace {

using namespace imbrt::link;

void check(bool ok) {
  if (!ok) std::abort();
}

bool payload_decodes(const RawFrame& f) {
  switch (f.header.type) {
    case MsgType::hello: { HelloMsg m; return decode_message(f, m) == DecodeStatus::ok; }
    case MsgType::sensor_sample: { SensorSampleMsg m; return decode_message(f, m) == DecodeStatus::ok; }
    case MsgType::actuator_command: { ActuatorCommandMsg m; return decode_message(f, m) == DecodeStatus::ok; }
    case MsgType::heartbeat: { HeartbeatMsg m; return decode_message(f, m) == DecodeStatus::ok; }
    case MsgType::telemetry: { TelemetryMsg m; return decode_message(f, m) == DecodeStatus::ok; }
    case MsgType::blob_begin: { BlobBeginMsg m; return decode_message(f, m) == DecodeStatus::ok; }
    case MsgType::blob_chunk: { BlobChunkMsg m; return decode_message(f, m) == DecodeStatus::ok; }
    case MsgType::blob_commit: { BlobCommitMsg m; return decode_message(f, m) == DecodeStatus::ok; }
    case MsgType::ack: { AckMsg m; return decode_message(f, m) == DecodeStatus::ok; }
    case MsgType::nack: { NackMsg m; return decode_message(f, m) == DecodeStatus::ok; }
  }
  return false;
}

struct Checker {
  Role self;
  LinkReceiver rx{self};
  bool have_last = false;  // in this epoch
  std::uint16_t last = 0;

  void push(std::byte b) {
    const LinkEvent e = rx.push(b);
    const LinkCounters& c = rx.counters();
    check(c.frames_seen == c.frames_accepted + c.dropped_total());
    if (e == LinkEvent::none || e == LinkEvent::dropped) return;
    const RawFrame& f = rx.frame();
    const TypeInfo t = type_info(static_cast<std::uint8_t>(f.header.type));
    check(t.known && sends(peer_of(self), t) && payload_decodes(f));
    check(kMinFrameBytes + f.payload.size() <= kMaxFrameBytes);
    if (e == LinkEvent::announced) {
      check(self == Role::host && f.header.type == MsgType::hello && f.header.session == 0);
      return;
    }
    if (e == LinkEvent::session_opened) {
      check(self == Role::device && f.header.type == MsgType::hello);
      have_last = false;  // a new epoch
    }
    check(f.header.session != 0 && f.header.session == rx.session());
    check(!have_last || sequence16_newer(f.header.sequence, last));
    have_last = true;
    last = f.header.sequence;
  }
  void open(std::uint32_t nonce) {
    rx.open_session(nonce);
    have_last = false;
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  Checker ch{in.ConsumeBool() ? Role::host : Role::device};
  std::vector<std::uint32_t> sessions{0, 1, 2};  // a few nonces, so that sessions repeat
  while (in.remaining_bytes() > 0) {
    switch (in.ConsumeIntegralInRange<int>(0, 3)) {
      case 0: {  // raw bytes
        for (std::uint8_t b : in.ConsumeBytes<std::uint8_t>(in.ConsumeIntegralInRange<std::size_t>(0, 64)))
          ch.push(static_cast<std::byte>(b));
        break;
      }
      case 1:
      case 2: {  // a sealed, encoded frame
        FrameHeader h;
        h.type = static_cast<MsgType>(in.ConsumeIntegralInRange<int>(0, 11));
        h.sequence = in.ConsumeIntegral<std::uint16_t>();
        h.session = sessions[in.ConsumeIntegralInRange<std::size_t>(0, sessions.size() - 1)];
        std::vector<std::byte> payload(type_info(static_cast<std::uint8_t>(h.type)).payload_bytes);
        if (in.ConsumeBool()) payload.resize(in.ConsumeIntegralInRange<std::size_t>(0, kMaxPayloadBytes + 2));
        for (auto& b : payload) b = static_cast<std::byte>(in.ConsumeIntegral<std::uint8_t>());
        if (h.type == MsgType::hello && !payload.empty() && in.ConsumeBool())
          payload[0] = static_cast<std::byte>(peer_of(ch.self));
        std::vector<std::byte> frame(payload.size() + kMinFrameBytes);
        const std::size_t n = seal_frame(h, payload, frame);
        if (n == 0) break;
        std::vector<std::byte> wire(max_encoded_bytes(n) + 1);
        wire[0] = std::byte{0};
        const std::size_t w = cobs_encode(std::span<const std::byte>(frame.data(), n), std::span(wire).subspan(1));
        check(w != 0);
        for (std::size_t i = 0; i < w + 1; ++i) ch.push(wire[i]);
        break;
      }
      default: {  // the host opens a session; or a new nonce appears
        const std::uint32_t nonce = in.ConsumeIntegral<std::uint32_t>();
        if (ch.self == Role::host && nonce != 0) ch.open(nonce);
        if (sessions.size() < 8) sessions.push_back(nonce);
        break;
      }
    }
  }
  return 0;
}
