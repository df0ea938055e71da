#pragma once
// A link endpoint's receive side: bytes in, accepted frames out, every
// dropped frame counted under its reason. The same class serves the
// firmware (Role::device) and the host (Role::host).
#include <array>
#include <cstddef>
#include <cstdint>

#include "core/link/frame_decoder.hpp"
#include "core/link/session_filter.hpp"

namespace imbrt::link {

struct LinkCounters {
  std::uint32_t frames_seen = 0;  // delimiters that ended a frame: accepted + dropped
  std::uint32_t idle_delimiters = 0;  // delimiters with nothing before them (not frames)
  std::uint32_t frames_accepted = 0;
  std::array<std::uint32_t, kDropReasonCount> dropped{};  // by DropReason code − 1

  std::uint32_t dropped_by(DropReason r) const { return dropped[static_cast<int>(r) - 1]; }
  std::uint32_t dropped_total() const {
    std::uint32_t n = 0;
    for (std::uint32_t d : dropped) n += d;
    return n;
  }
};

enum class LinkEvent : std::uint8_t {
  none,            // mid-frame
  frame,           // an accepted frame of the current session: frame()
  session_opened,  // device: this HELLO opened another session: frame()
  announced,       // host: the device (re)booted and announced itself: frame()
  dropped,         // last_drop() says why
};

class LinkReceiver {
 public:
  explicit LinkReceiver(Role self) : decoder_(self), session_(self) {}

  LinkEvent push(std::byte b) {
    const FrameResult f = decoder_.push(b);
    if (f.step == FrameStep::pending) return LinkEvent::none;
    if (f.step == FrameStep::idle) {
      count(counters_.idle_delimiters);
      return LinkEvent::none;
    }
    count(counters_.frames_seen);
    if (f.step == FrameStep::dropped) return drop(f.reason);
    const SessionResult s = session_.check(decoder_.frame().header);
    if (s.verdict == SessionVerdict::dropped) return drop(s.reason);
    count(counters_.frames_accepted);
    switch (s.verdict) {
      case SessionVerdict::session_opened: return LinkEvent::session_opened;
      case SessionVerdict::announced: return LinkEvent::announced;
      default: return LinkEvent::frame;
    }
  }

  // Host only: accept only frames of this session from now on.
  void open_session(std::uint32_t nonce) { session_.open(nonce); }

  const RawFrame& frame() const { return decoder_.frame(); }
  DropReason last_drop() const { return last_drop_; }
  const LinkCounters& counters() const { return counters_; }
  std::uint32_t session() const { return session_.session(); }

 private:
  static void count(std::uint32_t& c) {
    if (c != 0xFFFFFFFFu) ++c;
  }
  LinkEvent drop(DropReason r) {
    last_drop_ = r;
    count(counters_.dropped[static_cast<int>(r) - 1]);
    return LinkEvent::dropped;
  }

  FrameDecoder decoder_;
  SessionFilter session_;
  LinkCounters counters_{};
  DropReason last_drop_ = DropReason::too_long;
};

}  // namespace imbrt::link
