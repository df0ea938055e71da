#pragma once
// The typed messages of the link protocol, one struct per message type
// (docs/link-protocol.md, section 4). Each has kType, kPayloadBytes (fixed
// part), write() into a payload buffer and read() from an accepted frame's
// payload; encode_message / decode_message are the generic entry points.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>

#include "core/base/byte_io.hpp"
#include "core/base/tick.hpp"
#include "core/link/frame_decoder.hpp"
#include "core/link/link_format.hpp"
#include "core/link/link_sender.hpp"
#include "core/base/byte_io.hpp"

namespace imbrt::link {

using Payload = std::array<std::byte, kMaxPayloadBytes>;

// A compiled network's shape as HELLO reports it: role (blob role code),
// layer count and widths (input, then each layer's output).
struct NetworkShape {
  static constexpr int kMaxLayers = 8;  // the blob format's limit
  std::uint8_t role = 0;
  std::uint8_t layer_count = 0;  // 0: not compiled
  std::array<std::uint16_t, kMaxLayers + 1> dims{};
  friend bool operator==(const NetworkShape&, const NetworkShape&) = default;
};

template <class Model>
constexpr NetworkShape shape_of(std::uint8_t role) {
  static_assert(Model::kLayers <= NetworkShape::kMaxLayers);
  NetworkShape s;
  s.role = role;
  s.layer_count = static_cast<std::uint8_t>(Model::kLayers);
  s.dims[0] = static_cast<std::uint16_t>(Model::kIn);
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    ((s.dims[I + 1] = static_cast<std::uint16_t>(Model::template Layer<I>::kOut)), ...);
  }(std::make_index_sequence<Model::kLayers>{});
  return s;
}

struct HelloMsg {
  static constexpr MsgType kType = MsgType::hello;
  static constexpr std::size_t kPayloadBytes = type_info(static_cast<std::uint8_t>(kType)).payload_bytes;
  static constexpr std::uint8_t kNoNumberType = 0xFF;
  static constexpr std::size_t kShapeBytes = 2 + 2 * (NetworkShape::kMaxLayers + 1);
  static constexpr std::size_t kShapesAt = 8, kPlantAt = kShapesAt + 3 * kShapeBytes, kVersionAt = kPlantAt + 16;
  static constexpr std::size_t kDeployFlagsAt = kVersionAt + 4;
  static_assert(kDeployFlagsAt + 4 == kPayloadBytes);
  // deploy_flags (device): how the firmware treats deploys (docs/security.md).
  static constexpr std::uint32_t kDevelopmentFirmware = 1u << 0;  // accepts unsigned blobs
  static constexpr std::uint32_t kVerifiesSignatures = 1u << 1;   // has a key: accepts signed blobs

  Role role = Role::host;
  std::uint8_t number_type = kNoNumberType;
  std::uint16_t max_frame_bytes = kMaxFrameBytes;
  std::uint32_t control_period_us = 0;
  std::array<NetworkShape, 3> networks{};  // actor, VE, fallback
  std::array<char, 16> plant_id{};
  std::uint32_t firmware_version = 0;
  std::uint32_t deploy_flags = 0;  // the host's HELLO: 0

  std::size_t write(std::span<std::byte> p) const {
    le::put_u8(p, 0, static_cast<std::uint8_t>(role));
    le::put_u8(p, 1, number_type);
    le::put_u16(p, 2, max_frame_bytes);
    le::put_u32(p, 4, control_period_us);
    for (std::size_t n = 0; n < networks.size(); ++n) {
      const std::size_t at = kShapesAt + n * kShapeBytes;
      le::put_u8(p, at, networks[n].role);
      le::put_u8(p, at + 1, networks[n].layer_count);
      for (std::size_t d = 0; d < networks[n].dims.size(); ++d) le::put_u16(p, at + 2 + 2 * d, networks[n].dims[d]);
    }
    for (std::size_t i = 0; i < plant_id.size(); ++i) le::put_u8(p, kPlantAt + i, static_cast<std::uint8_t>(plant_id[i]));
    le::put_u32(p, kVersionAt, firmware_version);
    le::put_u32(p, kDeployFlagsAt, deploy_flags);
    return kPayloadBytes;
  }
  static bool read(std::span<const std::byte> p, HelloMsg& m) {
    if (p.size() != kPayloadBytes) return false;
    m.role = le::u8(p, 0) == 0 ? Role::host : Role::device;
    m.number_type = le::u8(p, 1);
    m.max_frame_bytes = le::u16(p, 2);
    m.control_period_us = le::u32(p, 4);
    for (std::size_t n = 0; n < m.networks.size(); ++n) {
      const std::size_t at = kShapesAt + n * kShapeBytes;
      m.networks[n].role = le::u8(p, at);
      m.networks[n].layer_count = le::u8(p, at + 1);
      for (std::size_t d = 0; d < m.networks[n].dims.size(); ++d) m.networks[n].dims[d] = le::u16(p, at + 2 + 2 * d);
    }
    for (std::size_t i = 0; i < m.plant_id.size(); ++i) m.plant_id[i] = static_cast<char>(le::u8(p, kPlantAt + i));
    m.firmware_version = le::u32(p, kVersionAt);
    m.deploy_flags = le::u32(p, kDeployFlagsAt);
    return true;
  }
};

struct SensorSampleMsg {
  static constexpr MsgType kType = MsgType::sensor_sample;
  static constexpr std::size_t kPayloadBytes = type_info(static_cast<std::uint8_t>(kType)).payload_bytes;
  static_assert(kPayloadBytes == 4 + 4 * kWireStateDim);

  Tick stamp = 0;
  std::array<float, kWireStateDim> value{};

  std::size_t write(std::span<std::byte> p) const {
    le::put_u32(p, 0, stamp);
    for (int i = 0; i < kWireStateDim; ++i) le::put_f32(p, 4 + 4 * static_cast<std::size_t>(i), value[i]);
    return kPayloadBytes;
  }
  static bool read(std::span<const std::byte> p, SensorSampleMsg& m) {
    if (p.size() != kPayloadBytes) return false;
    m.stamp = le::u32(p, 0);
    for (int i = 0; i < kWireStateDim; ++i) m.value[i] = le::f32(p, 4 + 4 * static_cast<std::size_t>(i));
    return true;
  }
};

struct ActuatorCommandMsg {
  static constexpr MsgType kType = MsgType::actuator_command;
  static constexpr std::size_t kPayloadBytes = type_info(static_cast<std::uint8_t>(kType)).payload_bytes;

  Tick tick = 0;
  std::uint16_t sample_sequence = 0;
  bool sample_used = false;
  std::uint8_t mode = 0;
  float command = 0;

  std::size_t write(std::span<std::byte> p) const {
    le::put_u32(p, 0, tick);
    le::put_u16(p, 4, sample_used ? sample_sequence : 0);
    le::put_u8(p, 6, sample_used ? 1 : 0);
    le::put_u8(p, 7, mode);
    le::put_f32(p, 8, command);
    return kPayloadBytes;
  }
  static bool read(std::span<const std::byte> p, ActuatorCommandMsg& m) {
    if (p.size() != kPayloadBytes) return false;
    m.tick = le::u32(p, 0);
    m.sample_sequence = le::u16(p, 4);
    m.sample_used = (le::u8(p, 6) & 1u) != 0;
    m.mode = le::u8(p, 7);
    m.command = le::f32(p, 8);
    return true;
  }
};

struct HeartbeatMsg {
  static constexpr MsgType kType = MsgType::heartbeat;
  static constexpr std::size_t kPayloadBytes = type_info(static_cast<std::uint8_t>(kType)).payload_bytes;

  Tick tick = 0;
  std::uint32_t count = 0;

  std::size_t write(std::span<std::byte> p) const {
    le::put_u32(p, 0, tick);
    le::put_u32(p, 4, count);
    return kPayloadBytes;
  }
  static bool read(std::span<const std::byte> p, HeartbeatMsg& m) {
    if (p.size() != kPayloadBytes) return false;
    m.tick = le::u32(p, 0);
    m.count = le::u32(p, 4);
    return true;
  }
};

struct TelemetryMsg {
  static constexpr MsgType kType = MsgType::telemetry;
  static constexpr std::size_t kPayloadBytes = type_info(static_cast<std::uint8_t>(kType)).payload_bytes;
  static_assert(kPayloadBytes == 28 + 4 * kDropReasonCount);

  std::uint8_t mode = 0;
  std::uint8_t last_verdict = 0;
  std::uint32_t steps = 0;
  std::uint32_t fallback_activations = 0;
  std::uint32_t safe_stop_activations = 0;
  std::uint32_t commands_sanitised = 0;
  std::uint32_t frames_accepted = 0;
  std::uint32_t idle_delimiters = 0;
  std::array<std::uint32_t, kDropReasonCount> frames_dropped{};  // by DropReason code − 1

  std::size_t write(std::span<std::byte> p) const {
    le::put_u8(p, 0, mode);
    le::put_u8(p, 1, last_verdict);
    le::put_u16(p, 2, 0);
    le::put_u32(p, 4, steps);
    le::put_u32(p, 8, fallback_activations);
    le::put_u32(p, 12, safe_stop_activations);
    le::put_u32(p, 16, commands_sanitised);
    le::put_u32(p, 20, frames_accepted);
    le::put_u32(p, 24, idle_delimiters);
    for (std::size_t i = 0; i < frames_dropped.size(); ++i) le::put_u32(p, 28 + 4 * i, frames_dropped[i]);
    return kPayloadBytes;
  }
  static bool read(std::span<const std::byte> p, TelemetryMsg& m) {
    if (p.size() != kPayloadBytes) return false;
    m.mode = le::u8(p, 0);
    m.last_verdict = le::u8(p, 1);
    m.steps = le::u32(p, 4);
    m.fallback_activations = le::u32(p, 8);
    m.safe_stop_activations = le::u32(p, 12);
    m.commands_sanitised = le::u32(p, 16);
    m.frames_accepted = le::u32(p, 20);
    m.idle_delimiters = le::u32(p, 24);
    for (std::size_t i = 0; i < m.frames_dropped.size(); ++i) m.frames_dropped[i] = le::u32(p, 28 + 4 * i);
    return true;
  }
};

struct BlobBeginMsg {
  static constexpr MsgType kType = MsgType::blob_begin;
  static constexpr std::size_t kPayloadBytes = type_info(static_cast<std::uint8_t>(kType)).payload_bytes;

  std::uint32_t total_length = 0;
  std::uint32_t blob_crc = 0;
  std::uint8_t slot = 0;

  std::size_t write(std::span<std::byte> p) const {
    le::put_u32(p, 0, total_length);
    le::put_u32(p, 4, blob_crc);
    le::put_u32(p, 8, slot);  // slot and three reserved zero bytes
    return kPayloadBytes;
  }
  static bool read(std::span<const std::byte> p, BlobBeginMsg& m) {
    if (p.size() != kPayloadBytes) return false;
    m.total_length = le::u32(p, 0);
    m.blob_crc = le::u32(p, 4);
    m.slot = le::u8(p, 8);
    return true;
  }
};

// `data` views the caller's bytes (write) or the frame's payload (read).
struct BlobChunkMsg {
  static constexpr MsgType kType = MsgType::blob_chunk;
  static constexpr std::size_t kPayloadBytes = kChunkHeaderBytes;  // fixed part

  std::uint32_t offset = 0;
  std::uint32_t chunk_crc = 0;
  std::span<const std::byte> data{};

  // Returns 0 if the data is empty or longer than kMaxChunkData.
  std::size_t write(std::span<std::byte> p) const {
    if (data.empty() || data.size() > kMaxChunkData || p.size() < kChunkHeaderBytes + data.size()) return 0;
    le::put_u32(p, 0, offset);
    le::put_u16(p, 4, static_cast<std::uint16_t>(data.size()));
    le::put_u16(p, 6, 0);
    le::put_u32(p, 8, chunk_crc);
    for (std::size_t i = 0; i < data.size(); ++i) p[kChunkHeaderBytes + i] = data[i];
    return kChunkHeaderBytes + data.size();
  }
  static bool read(std::span<const std::byte> p, BlobChunkMsg& m) {
    if (p.size() < kChunkHeaderBytes) return false;
    const std::size_t n = le::u16(p, 4);
    if (n > kMaxChunkData || p.size() != kChunkHeaderBytes + n) return false;  // n == 0: NACKed empty_chunk
    m.offset = le::u32(p, 0);
    m.chunk_crc = le::u32(p, 8);
    m.data = p.subspan(kChunkHeaderBytes, n);
    return true;
  }
};

struct BlobCommitMsg {
  static constexpr MsgType kType = MsgType::blob_commit;
  static constexpr std::size_t kPayloadBytes = type_info(static_cast<std::uint8_t>(kType)).payload_bytes;

  std::uint32_t total_length = 0;
  std::uint32_t blob_crc = 0;

  std::size_t write(std::span<std::byte> p) const {
    le::put_u32(p, 0, total_length);
    le::put_u32(p, 4, blob_crc);
    return kPayloadBytes;
  }
  static bool read(std::span<const std::byte> p, BlobCommitMsg& m) {
    if (p.size() != kPayloadBytes) return false;
    m.total_length = le::u32(p, 0);
    m.blob_crc = le::u32(p, 4);
    return true;
  }
};

// Code 1 is reserved (an early draft's `no_session`: never sent, since a
// device without a session drops frames instead of answering them).
enum class NackReason : std::uint8_t {
  none = 0,
  bad_chunk_crc = 2,
  bad_offset,
  bad_blob_crc,
  truncated,
  bad_shape,
  bad_plant,
  busy,  // ROLLBACK or a query while a transfer is open: the transfer stays open
  unsupported,
  too_large,              // BLOB_BEGIN: the blob does not fit a slot
  no_previous,            // ROLLBACK: no earlier valid blob than the running one but the built-in
  generation_exhausted,   // BLOB_BEGIN: the slots hold the last generation number; no newer one exists
  empty_chunk,            // BLOB_CHUNK of length 0
  // BLOB_COMMIT of a blob that is not signed as the firmware demands
  // (core/signature/verify_image.hpp; docs/security.md):
  unsigned_refused,  // no manifest, on a release firmware
  bad_manifest,      // the bytes after the blob are not its manifest
  wrong_key,         // signed by a key the firmware does not trust
  bad_signature,     // hash or signature does not match: forged or corrupted
  old_version,       // security version below the device's stored minimum; ROLLBACK: target below it
};

constexpr const char* to_string(NackReason r) {
  switch (r) {
    case NackReason::none: return "none";
    case NackReason::bad_chunk_crc: return "bad_chunk_crc";
    case NackReason::bad_offset: return "bad_offset";
    case NackReason::bad_blob_crc: return "bad_blob_crc";
    case NackReason::truncated: return "truncated";
    case NackReason::bad_shape: return "bad_shape";
    case NackReason::bad_plant: return "bad_plant";
    case NackReason::busy: return "busy";
    case NackReason::unsupported: return "unsupported";
    case NackReason::too_large: return "too_large";
    case NackReason::no_previous: return "no_previous";
    case NackReason::generation_exhausted: return "generation_exhausted";
    case NackReason::empty_chunk: return "empty_chunk";
    case NackReason::unsigned_refused: return "unsigned_refused";
    case NackReason::bad_manifest: return "bad_manifest";
    case NackReason::wrong_key: return "wrong_key";
    case NackReason::bad_signature: return "bad_signature";
    case NackReason::old_version: return "old_version";
  }
  return "unknown";
}

// BLOB_COMMIT with total_length 0 and blob_crc 0 is ROLLBACK (docs/link-protocol.md).
constexpr bool is_rollback(std::uint32_t total_length, std::uint32_t blob_crc) {
  return total_length == 0 && blob_crc == 0;
}

// BLOB_COMMIT with total_length 0xFFFFFFFF (never a blob's length) is a
// QUERY: which blob runs? Always NACKed (bad_offset, or busy inside a
// transfer, which it leaves open), `detail` the running blob's identity.
inline constexpr std::uint32_t kQueryLength = 0xFFFFFFFFu;
constexpr bool is_query(std::uint32_t total_length) { return total_length == kQueryLength; }

// ACK and NACK share one layout; NACK carries a reason.
template <MsgType T>
struct AckLikeMsg {
  static constexpr MsgType kType = T;
  static constexpr std::size_t kPayloadBytes = type_info(static_cast<std::uint8_t>(kType)).payload_bytes;

  std::uint8_t acked_type = 0;
  NackReason reason = NackReason::none;
  std::uint16_t acked_sequence = 0;
  std::uint32_t detail = 0;

  std::size_t write(std::span<std::byte> p) const {
    le::put_u8(p, 0, acked_type);
    le::put_u8(p, 1, static_cast<std::uint8_t>(reason));
    le::put_u16(p, 2, acked_sequence);
    le::put_u32(p, 4, detail);
    return kPayloadBytes;
  }
  static bool read(std::span<const std::byte> p, AckLikeMsg& m) {
    if (p.size() != kPayloadBytes) return false;
    m.acked_type = le::u8(p, 0);
    m.reason = static_cast<NackReason>(le::u8(p, 1));
    m.acked_sequence = le::u16(p, 2);
    m.detail = le::u32(p, 4);
    return true;
  }
};
using AckMsg = AckLikeMsg<MsgType::ack>;
using NackMsg = AckLikeMsg<MsgType::nack>;

// Encodes `m` as the sender's next frame. Returns the bytes to send (0: `m`
// does not encode, e.g. an empty or over-long blob chunk).
template <class M>
std::size_t encode_message(LinkSender& sender, const M& m, EncodedFrame& out) {
  Payload p{};
  const std::size_t n = m.write(p);
  if (n == 0) return 0;
  return sender.encode(M::kType, std::span<const std::byte>(p.data(), n), out);
}

enum class DecodeStatus : std::uint8_t { ok, wrong_type, bad_length };

template <class M>
DecodeStatus decode_message(const RawFrame& f, M& out) {
  if (f.header.type != M::kType) return DecodeStatus::wrong_type;
  return M::read(f.payload, out) ? DecodeStatus::ok : DecodeStatus::bad_length;
}

}  // namespace imbrt::link
