#pragma once
// Sensor samples on a packet link travel as fixed 28-byte frames:
//
//   u32 sequence | u32 stamp (tick) | f32 value[4] | u32 CRC-32 of bytes [0, 24)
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
// receiver adopt the new sequence: the first kResyncFrames − 1 are dropped
// (out_of_order), the next is accepted. From then on a frame stamped before
// the new session's first frame is refused, so frames of the old session that
// arrive late are not taken for new ones (docs/runtime.md).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/base/byte_io.hpp"
#include "core/base/crc32.hpp"
#include "core/control/sample.hpp"
#include "core/base/tick.hpp"

namespace imbrt {

inline constexpr std::size_t kSensorFrameBytes = 28;
inline constexpr int kResyncFrames = 4;
using SensorFrameBytes = std::array<std::byte, kSensorFrameBytes>;

enum class FrameVerdict : std::uint8_t { accepted = 0, wrong_size, bad_crc, duplicate, out_of_order };

inline SensorFrameBytes encode_sensor_frame(std::uint32_t sequence, Tick stamp, const StateVector& value) {
  SensorFrameBytes b{};
  le::put_u32(b, 0, sequence);
  le::put_u32(b, 4, stamp);
  for (int i = 0; i < kStateDim; ++i) le::put_f32(b, 8 + 4 * static_cast<std::size_t>(i), value[i]);
  le::put_u32(b, 24, crc32(std::span<const std::byte>(b.data(), 24)));
  return b;
}

class FrameReceiver {
 public:
  // On `accepted`, fills `out` (present = true); otherwise leaves it alone.
  FrameVerdict receive(std::span<const std::byte> bytes, SensorSample& out) {
    if (bytes.size() != kSensorFrameBytes) return FrameVerdict::wrong_size;
    if (crc32(bytes.first(24)) != le::u32(bytes, 24)) return FrameVerdict::bad_crc;
    const std::uint32_t seq = le::u32(bytes, 0);
    const Tick stamp = le::u32(bytes, 4);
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
    for (int i = 0; i < kStateDim; ++i) out.value[i] = le::f32(bytes, 8 + 4 * static_cast<std::size_t>(i));
    return FrameVerdict::accepted;
  }
  void reset() { *this = FrameReceiver{}; }

 private:
  // A restart candidate: continues the run (newer by sequence and stamp than
  // its last frame) or starts a new one. True once the run is long enough.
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
