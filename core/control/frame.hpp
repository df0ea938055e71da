#pragma once
// Sensor samples on a packet link travel as fixed-size frames (28 bytes for
// the cart-pole's four state components):
//
//   u32 sequence | u32 stamp (tick) | f32 value[kStateDim] | u32 CRC-32 of the bytes before it
//
// little-endian, the blob format's CRC-32. The receiver drops a frame that
// fails the CRC (bit flips), and one whose sequence number is not newer than
// the last accepted (duplicates, reordering, replays), and says which it was
// so the health record can count it.
//
// A sender that restarts counts from 0 again. Its frames are then "older" by
// sequence, but they carry stamps newer than any frame accepted so far, which
// no duplicate or replay of an accepted frame can. kResyncFrames such frames
// in a row, each newer than the one before by sequence and stamp, make the
// receiver adopt the restarted sequence: the first kResyncFrames − 1 are dropped
// (out_of_order), the next is accepted. From then on a frame stamped before
// the restarted session's first frame is refused, so frames of the old session that
// arrive late are not taken for current ones (docs/runtime.md).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/base/byte_io.hpp"
#include "core/base/crc32.hpp"
#include "core/control/sample.hpp"
#include "core/base/tick.hpp"

namespace imbrt {

inline constexpr int kResyncFrames = 4;

namespace frame {
inline constexpr std::size_t kSequence = 0;  // u32
inline constexpr std::size_t kStamp = 4;     // u32
inline constexpr std::size_t kValue = 8;     // f32[state_dim]
constexpr std::size_t crc_offset(int state_dim) { return kValue + 4 * static_cast<std::size_t>(state_dim); }
}  // namespace frame

constexpr std::size_t sensor_frame_bytes(int state_dim) { return frame::crc_offset(state_dim) + 4; }
template <int StateDim>
using SensorFrameBytesT = std::array<std::byte, sensor_frame_bytes(StateDim)>;

enum class FrameVerdict : std::uint8_t { accepted = 0, wrong_size, bad_crc, duplicate, out_of_order };

template <std::size_t StateDim>
SensorFrameBytesT<static_cast<int>(StateDim)> encode_sensor_frame(std::uint32_t sequence, Tick stamp,
                                                                  const std::array<float, StateDim>& value) {
  constexpr std::size_t crc_at = frame::crc_offset(static_cast<int>(StateDim));
  SensorFrameBytesT<static_cast<int>(StateDim)> b{};
  le::put_u32(b, frame::kSequence, sequence);
  le::put_u32(b, frame::kStamp, stamp);
  for (std::size_t i = 0; i < StateDim; ++i) le::put_f32(b, frame::kValue + 4 * i, value[i]);
  le::put_u32(b, crc_at, crc32(std::span<const std::byte>(b.data(), crc_at)));
  return b;
}

// Plant is a plant profile (core/plants/<plant>/profile.hpp).
template <class Plant>
class FrameReceiverT {
  static constexpr int kStateDim = Plant::kStateDim;
  static constexpr std::size_t kFrameBytes = sensor_frame_bytes(kStateDim);
  static constexpr std::size_t kCrcAt = frame::crc_offset(kStateDim);

 public:
  // On `accepted`, fills `out` (present = true); otherwise leaves it alone.
  FrameVerdict receive(std::span<const std::byte> bytes, SensorSampleT<Plant>& out) {
    if (bytes.size() != kFrameBytes) return FrameVerdict::wrong_size;
    if (crc32(bytes.first(kCrcAt)) != le::u32(bytes, kCrcAt)) return FrameVerdict::bad_crc;
    const std::uint32_t seq = le::u32(bytes, frame::kSequence);
    const Tick stamp = le::u32(bytes, frame::kStamp);
    if (!have_last_ || sequence_newer(seq, last_sequence_)) {
      if (have_floor_ && sequence_newer(floor_stamp_, stamp)) return FrameVerdict::out_of_order;
      run_length_ = 0;
      accept(seq, stamp);
    } else if (sequence_newer(stamp, newest_stamp_)) {
      if (!extends_run(seq, stamp)) return FrameVerdict::out_of_order;
      floor_stamp_ = run_first_stamp_;
      have_floor_ = true;
      run_length_ = 0;
      accept(seq, stamp);
    } else {
      return seq == last_sequence_ ? FrameVerdict::duplicate : FrameVerdict::out_of_order;
    }
    out.present = true;
    out.sequence = seq;
    out.stamp = stamp;
    for (int i = 0; i < kStateDim; ++i) out.value[i] = le::f32(bytes, frame::kValue + 4 * static_cast<std::size_t>(i));
    return FrameVerdict::accepted;
  }
  void reset() { *this = FrameReceiverT{}; }

 private:
  // A restart candidate: continues the run (newer by sequence and stamp than
  // its last frame) or starts another one. True once the run is long enough.
  bool extends_run(std::uint32_t seq, Tick stamp) {
    const bool continues = run_length_ > 0 && sequence_newer(seq, run_sequence_) && sequence_newer(stamp, run_stamp_);
    if (!continues) {
      run_length_ = 0;
      run_first_stamp_ = stamp;
    }
    ++run_length_;
    run_sequence_ = seq;
    run_stamp_ = stamp;
    return run_length_ >= kResyncFrames;
  }

  void accept(std::uint32_t seq, Tick stamp) {
    last_sequence_ = seq;
    if (!have_last_ || sequence_newer(stamp, newest_stamp_)) newest_stamp_ = stamp;
    have_last_ = true;
    // Past half the tick range the floor comparison would wrap; by then (18
    // minutes on) nothing of the old session is still in flight.
    if (have_floor_ && elapsed_ticks(newest_stamp_, floor_stamp_) > kFloorLifetimeTicks) have_floor_ = false;
  }

  static constexpr std::uint32_t kFloorLifetimeTicks = 1u << 30;

  std::uint32_t last_sequence_ = 0;
  Tick newest_stamp_ = 0;  // the newest stamp accepted
  bool have_last_ = false;
  int run_length_ = 0;     // restart candidates in a row
  std::uint32_t run_sequence_ = 0;
  Tick run_stamp_ = 0;
  Tick run_first_stamp_ = 0;
  Tick floor_stamp_ = 0;   // after a resync: frames stamped earlier belong to the old session
  bool have_floor_ = false;
};

}  // namespace imbrt
