#pragma once
// The link protocol's fixed facts (docs/link-protocol.md): frame layout,
// compile-time lengths, message types, who sends which, and the reasons a
// receiver drops a frame. Everything else in core/link/ derives from these.
#include <array>
#include <cstddef>
#include <cstdint>

#include "core/link/cobs.hpp"

namespace imbrt::link {

inline constexpr std::uint8_t kProtocolVersion = 1;
inline constexpr std::size_t kHeaderBytes = 8;  // version, type, u16 sequence, u32 session
inline constexpr std::size_t kCrcBytes = 4;
inline constexpr std::size_t kMinFrameBytes = kHeaderBytes + kCrcBytes;
inline constexpr std::size_t kChunkHeaderBytes = 12;  // blob chunk: offset, length, reserved, CRC
inline constexpr std::size_t kMaxChunkData = 256;
inline constexpr std::size_t kMaxPayloadBytes = kChunkHeaderBytes + kMaxChunkData;
inline constexpr std::size_t kMaxFrameBytes = kHeaderBytes + kMaxPayloadBytes + kCrcBytes;
// On the wire a frame is 0x00 | COBS(frame) | 0x00 (the leading delimiter
// closes whatever garbage came before, so it cannot swallow the frame).
inline constexpr std::size_t kMaxEncodedBytes = 1 + max_encoded_bytes(kMaxFrameBytes);
static_assert(kMaxFrameBytes == 280 && kMaxEncodedBytes == 284, "docs/link-protocol.md, section 2");

enum class Role : std::uint8_t { host = 0, device = 1 };
constexpr Role peer_of(Role r) { return r == Role::host ? Role::device : Role::host; }

enum class MsgType : std::uint8_t {
  hello = 0x01,
  sensor_sample = 0x02,
  actuator_command = 0x03,
  heartbeat = 0x04,
  telemetry = 0x05,
  blob_begin = 0x06,
  blob_chunk = 0x07,
  blob_commit = 0x08,
  ack = 0x09,
  nack = 0x0A,
};

// The sample carries this many floats in protocol version 1 (docs/link-protocol.md);
// a plant profile with another state width needs the next protocol version, and
// each end checks its profile against it at compile time.
inline constexpr int kWireStateDim = 4;

struct TypeInfo {
  bool known = false;
  bool host_sends = false;
  bool device_sends = false;
  std::size_t payload_bytes = 0;  // blob chunk: its fixed part (kChunkHeaderBytes)
};

constexpr TypeInfo type_info(std::uint8_t type) {
  switch (static_cast<MsgType>(type)) {
    case MsgType::hello: return {true, true, true, 92};
    case MsgType::sensor_sample: return {true, true, false, 20};
    case MsgType::actuator_command: return {true, false, true, 12};
    case MsgType::heartbeat: return {true, true, true, 8};
    case MsgType::telemetry: return {true, false, true, 76};
    case MsgType::blob_begin: return {true, true, false, 12};
    case MsgType::blob_chunk: return {true, true, false, kChunkHeaderBytes};
    case MsgType::blob_commit: return {true, true, false, 8};
    case MsgType::ack: return {true, true, true, 8};
    case MsgType::nack: return {true, true, true, 8};
  }
  return {};
}

constexpr bool sends(Role r, const TypeInfo& t) { return r == Role::host ? t.host_sends : t.device_sends; }

// Why a frame was dropped; codes as on the wire (TELEMETRY) and in the spec,
// in the order the receiver checks them.
enum class DropReason : std::uint8_t {
  too_long = 1,
  bad_cobs,
  too_short,
  bad_crc,
  bad_version,
  unknown_type,
  bad_length,
  bad_direction,
  no_session,
  wrong_session,
  stale_session,
  replayed,
};
inline constexpr int kDropReasonCount = 12;

constexpr const char* to_string(DropReason r) {
  switch (r) {
    case DropReason::too_long: return "too_long";
    case DropReason::bad_cobs: return "bad_cobs";
    case DropReason::too_short: return "too_short";
    case DropReason::bad_crc: return "bad_crc";
    case DropReason::bad_version: return "bad_version";
    case DropReason::unknown_type: return "unknown_type";
    case DropReason::bad_length: return "bad_length";
    case DropReason::bad_direction: return "bad_direction";
    case DropReason::no_session: return "no_session";
    case DropReason::wrong_session: return "wrong_session";
    case DropReason::stale_session: return "stale_session";
    case DropReason::replayed: return "replayed";
  }
  return "unknown";
}

struct FrameHeader {
  std::uint8_t version = kProtocolVersion;
  MsgType type = MsgType::heartbeat;
  std::uint16_t sequence = 0;
  std::uint32_t session = 0;  // 0: no session (only a device's announcement HELLO)
};

// 16-bit serial-number arithmetic: a is newer than b.
constexpr bool sequence16_newer(std::uint16_t a, std::uint16_t b) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(a - b)) > 0;
}

}  // namespace imbrt::link
