#pragma once
// The session half of a link receiver (docs/link-protocol.md, section 3):
// which session a frame must belong to and which sequence numbers are new.
// The host is the session master and opens sessions; the device adopts the
// host's HELLO. Within a session no frame is accepted twice or out of order;
// after either side restarts, no frame of an earlier session is accepted.
#include <cstdint>

#include "core/link/link_format.hpp"

namespace imbrt::link {

enum class SessionVerdict : std::uint8_t {
  accepted,        // a frame of the current session, newer than the last
  session_opened,  // device: a host HELLO opened another session (now current)
  announced,       // host: a device boot HELLO (session 0): open another session
  dropped,         // see `reason`
};

struct SessionResult {
  SessionVerdict verdict = SessionVerdict::dropped;
  DropReason reason = DropReason::replayed;  // when dropped
};

class SessionFilter {
 public:
  explicit SessionFilter(Role self) : self_(self) {}

  // Host only: every frame from now on must carry `nonce` (non-zero).
  void open(std::uint32_t nonce) {
    previous_ = current_;
    current_ = nonce;
    have_last_ = false;
  }

  SessionResult check(const FrameHeader& h) {
    const bool hello = h.type == MsgType::hello;
    if (self_ == Role::host && hello && h.session == 0) return {SessionVerdict::announced, {}};
    if (self_ == Role::device && hello && h.session == 0) return drop(DropReason::wrong_session);
    if (self_ == Role::device && hello && h.session != current_) {
      if (h.session == previous_) return drop(DropReason::stale_session);
      previous_ = current_;
      current_ = h.session;
      have_last_ = true;
      last_ = h.sequence;
      return {SessionVerdict::session_opened, {}};
    }
    if (current_ == 0) return drop(DropReason::no_session);
    if (h.session != current_) return drop(DropReason::wrong_session);
    if (have_last_ && !sequence16_newer(h.sequence, last_)) return drop(DropReason::replayed);
    have_last_ = true;
    last_ = h.sequence;
    return {SessionVerdict::accepted, {}};
  }

  std::uint32_t session() const { return current_; }  // 0: none

 private:
  static SessionResult drop(DropReason r) { return {SessionVerdict::dropped, r}; }

  Role self_;
  std::uint32_t current_ = 0;
  std::uint32_t previous_ = 0;
  bool have_last_ = false;
  std::uint16_t last_ = 0;  // the last accepted sequence of this session
};

}  // namespace imbrt::link
