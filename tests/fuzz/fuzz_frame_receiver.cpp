// libFuzzer target: the sensor frame receiver (core/control/frame.hpp) over an
// arbitrary byte stream cut into frames of arbitrary sizes, half of them with
// a valid CRC so that the sequence logic is reached. Invariants: only 28-byte
// frames with a matching CRC are accepted; an accepted frame is newer than the
// last accepted one by sequence, or (a sender restart) newer by stamp than
// every stamp accepted so far — so neither a duplicate nor a replay of the
// last accepted frame is ever accepted; its fields are the frame's bytes; a
// refused frame leaves the output sample untouched; encode_sensor_frame
// round-trips through a fresh receiver.
#include <fuzzer/FuzzedDataProvider.h>

#include <cstdlib>
#include <cstring>
#include <vector>

#include "core/base/crc32.hpp"
#include "core/plants/cartpole/runtime.hpp"

namespace {

using namespace imbrt;
using namespace imbrt::cartpole;

std::uint32_t u32_at(const std::vector<std::byte>& b, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(b[at + i]) << (8 * i);
  return v;
}

void seal(std::vector<std::byte>& frame) {
  const std::uint32_t crc = crc32(std::span<const std::byte>(frame.data(), 24));
  for (int i = 0; i < 4; ++i) frame[24 + i] = static_cast<std::byte>(crc >> (8 * i));
}

void check_accepted(const std::vector<std::byte>& frame, const SensorSample& s) {
  if (!s.present || s.sequence != u32_at(frame, 0) || s.stamp != u32_at(frame, 4)) std::abort();
  if (std::memcmp(s.value.data(), frame.data() + 8, 16) != 0) std::abort();  // little-endian host
}

void round_trip(const SensorSample& s) {
  const SensorFrameBytes bytes = encode_sensor_frame(s.sequence, s.stamp, s.value);
  FrameReceiver fresh;
  SensorSample again;
  if (fresh.receive(bytes, again) != FrameVerdict::accepted) std::abort();
  if (again.sequence != s.sequence || again.stamp != s.stamp ||
      std::memcmp(again.value.data(), s.value.data(), sizeof s.value) != 0)
    std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  FrameReceiver rx;
  bool have_last = false;
  std::uint32_t last = 0;
  Tick newest_stamp = 0;
  while (in.remaining_bytes() > 0) {
    const bool exact = in.ConsumeBool();
    const bool sealed = in.ConsumeBool();
    const std::size_t n = exact ? kSensorFrameBytes : in.ConsumeIntegralInRange<std::size_t>(0, 40);
    std::vector<std::byte> frame(n);
    const auto raw = in.ConsumeBytes<std::uint8_t>(n);
    if (!raw.empty()) std::memcpy(frame.data(), raw.data(), raw.size());
    if (sealed && n == kSensorFrameBytes) seal(frame);

    SensorSample out;
    out.stamp = 0xDEADBEEF;  // a refused frame must leave this alone
    const SensorSample before = out;
    const FrameVerdict v = rx.receive(frame, out);
    if (v != FrameVerdict::accepted) {
      if (std::memcmp(&out, &before, sizeof out) != 0) std::abort();
      if (n != kSensorFrameBytes && v != FrameVerdict::wrong_size) std::abort();
      continue;
    }
    if (n != kSensorFrameBytes || crc32(std::span<const std::byte>(frame.data(), 24)) != u32_at(frame, 24))
      std::abort();
    check_accepted(frame, out);
    if (have_last && !sequence_newer(out.sequence, last) && !sequence_newer(out.stamp, newest_stamp)) std::abort();
    if (!have_last || sequence_newer(out.stamp, newest_stamp)) newest_stamp = out.stamp;
    have_last = true;
    last = out.sequence;
    round_trip(out);
  }
  return 0;
}
