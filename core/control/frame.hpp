#pragma once
// Sensor samples on a packet link travel as fixed 28-byte frames:
//
//   u32 sequence | u32 stamp (tick) | f32 value[4] | u32 CRC-32 of bytes [0, 24)
//
// little-endian, the blob format's CRC-32. The receiver drops a frame that
// fails the CRC (bit flips), and one whose sequence number is not newer than
// the last accepted (duplicates, reordering), and says which it was so the
// health record can count it.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "core/blob/crc32.hpp"
#include "core/control/sample.hpp"
#include "core/control/tick.hpp"

namespace imbrt {

inline constexpr std::size_t kSensorFrameBytes = 28;
using SensorFrameBytes = std::array<std::byte, kSensorFrameBytes>;

enum class FrameVerdict : std::uint8_t { accepted = 0, wrong_size, bad_crc, duplicate, out_of_order };

namespace frame_detail {
inline void put_u32(std::byte* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::byte>((v >> (8 * i)) & 0xFFu);
}
inline std::uint32_t get_u32(const std::byte* p) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(p[i]) << (8 * i);
  return v;
}
inline std::uint32_t float_bits(float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}
inline float bits_float(std::uint32_t u) {
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}
}  // namespace frame_detail

inline SensorFrameBytes encode_sensor_frame(std::uint32_t sequence, Tick stamp, const StateVector& value) {
  using namespace frame_detail;
  SensorFrameBytes b{};
  put_u32(&b[0], sequence);
  put_u32(&b[4], stamp);
  for (int i = 0; i < kStateDim; ++i) put_u32(&b[8 + 4 * i], float_bits(value[i]));
  put_u32(&b[24], crc32(std::span<const std::byte>(b.data(), 24)));
  return b;
}

class FrameReceiver {
 public:
  // On `accepted`, fills `out` (present = true); otherwise leaves it alone.
  FrameVerdict receive(std::span<const std::byte> bytes, SensorSample& out) {
    using namespace frame_detail;
    if (bytes.size() != kSensorFrameBytes) return FrameVerdict::wrong_size;
    if (crc32(bytes.first(24)) != get_u32(&bytes[24])) return FrameVerdict::bad_crc;
    const std::uint32_t seq = get_u32(&bytes[0]);
    if (have_last_ && seq == last_sequence_) return FrameVerdict::duplicate;
    if (have_last_ && !sequence_newer(seq, last_sequence_)) return FrameVerdict::out_of_order;
    last_sequence_ = seq;
    have_last_ = true;
    out.present = true;
    out.sequence = seq;
    out.stamp = get_u32(&bytes[4]);
    for (int i = 0; i < kStateDim; ++i) out.value[i] = bits_float(get_u32(&bytes[8 + 4 * i]));
    return FrameVerdict::accepted;
  }
  void reset() { *this = FrameReceiver{}; }

 private:
  std::uint32_t last_sequence_ = 0;
  bool have_last_ = false;
};

}  // namespace imbrt
