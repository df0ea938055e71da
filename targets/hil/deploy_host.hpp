#pragma once
// The host end of a deploy (docs/link-protocol.md, BLOB_*): BLOB_BEGIN, the
// blob in chunks of up to 256 bytes each with its CRC, BLOB_COMMIT; each
// frame waits for its ACK or NACK. A timeout or a NACK bad_chunk_crc resends
// the frame (a newer sequence); a NACK bad_offset resumes from the offset the
// device expects; any other NACK is the device's refusal and ends the deploy
// with its reason (the running blob keeps controlling). Runs inside an open
// session, between two lockstep periods, on the session's sender and receiver.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>

#include "core/base/crc32.hpp"
#include "core/link/link_receiver.hpp"
#include "core/link/link_sender.hpp"
#include "core/link/messages.hpp"

namespace imb::hil {

struct DeployOptions {
  std::size_t chunk_bytes = imbrt::link::kMaxChunkData;
  int attempts = 5;  // per frame
  int reply_timeout_ms = 10000;
  std::function<void(std::size_t done, std::size_t total)> progress{};
};

struct DeployOutcome {
  bool ok = false;
  imbrt::link::NackReason reason = imbrt::link::NackReason::none;  // the device's refusal
  std::string error;                 // empty if the device answered (ok or refused)
  std::uint32_t running_blob = 0;    // answer to commit / rollback: the running blob's CRC-32 trailer (its identity)
  int frames = 0, retries = 0;
  std::size_t wire_bytes = 0;        // encoded bytes sent, delimiters included
};

struct DeployAnswer {
  bool answered = false;
  imbrt::link::AckMsg reply{};  // reason none: ACK
};

template <class Link>
class DeploySender {
 public:
  DeploySender(Link& link, imbrt::link::LinkSender& tx, imbrt::link::LinkReceiver& rx, DeployOptions o = {})
      : link_(link), tx_(tx), rx_(rx), o_(std::move(o)) {}

  DeployOutcome deploy(std::span<const std::byte> blob) {
    DeployOutcome out;
    const std::uint32_t crc = imbrt::crc32(blob);
    imbrt::link::BlobBeginMsg begin;
    begin.total_length = static_cast<std::uint32_t>(blob.size());
    begin.blob_crc = crc;
    if (!exchange(begin, out)) return out;
    std::size_t at = 0;
    while (at < blob.size()) {
      imbrt::link::BlobChunkMsg c;
      c.offset = static_cast<std::uint32_t>(at);
      c.data = blob.subspan(at, std::min(o_.chunk_bytes, blob.size() - at));
      c.chunk_crc = imbrt::crc32(c.data);
      DeployAnswer a = exchange_raw(c, out);
      if (!a.answered) return fail(out, "no answer to BLOB_CHUNK at offset " + std::to_string(at));
      if (a.reply.reason == imbrt::link::NackReason::bad_offset && a.reply.detail < blob.size() && out.retries < 64) {
        at = a.reply.detail;  // resume where the device is
        ++out.retries;
        continue;
      }
      if (a.reply.reason != imbrt::link::NackReason::none) return refused(out, a);
      at = a.reply.detail;
      if (o_.progress) o_.progress(at, blob.size());
    }
    imbrt::link::BlobCommitMsg commit;
    commit.total_length = begin.total_length;
    commit.blob_crc = crc;
    exchange(commit, out);
    return out;
  }

  // Which blob the device runs: a QUERY (BLOB_COMMIT of length 0xFFFFFFFF),
  // NACKed with the running blob's identity (ok: that answer came):
  // bad_offset, or busy inside a transfer (which it leaves open).
  DeployOutcome query_running() {
    DeployOutcome out;
    imbrt::link::BlobCommitMsg probe;
    probe.total_length = imbrt::link::kQueryLength;  // never a transfer's length (nor ROLLBACK's 0)
    const DeployAnswer a = exchange_raw(probe, out);
    if (!a.answered) return fail(out, "no answer from the device");
    out.reason = a.reply.reason;
    out.ok = a.reply.reason == imbrt::link::NackReason::bad_offset || a.reply.reason == imbrt::link::NackReason::busy;
    out.running_blob = a.reply.detail;
    return out;
  }

  DeployOutcome rollback() {
    DeployOutcome out;
    exchange(imbrt::link::BlobCommitMsg{}, out);  // length 0, CRC 0: ROLLBACK
    return out;
  }

  // One frame and its answer, resent on a timeout or a NACK bad_chunk_crc.
  template <class M>
  DeployAnswer exchange_raw(const M& m, DeployOutcome& out) {
    DeployAnswer a;
    for (int attempt = 0; attempt < o_.attempts; ++attempt) {
      if (attempt > 0) ++out.retries;
      imbrt::link::EncodedFrame f;
      const std::size_t n = imbrt::link::encode_message(tx_, m, f);
      const std::uint16_t sequence = static_cast<std::uint16_t>(tx_.next_sequence() - 1);
      link_.write(std::span<const std::byte>(f.data(), n));
      ++out.frames;
      out.wire_bytes += n;
      a = await_answer(static_cast<std::uint8_t>(M::kType), sequence);
      if (a.answered && a.reply.reason != imbrt::link::NackReason::bad_chunk_crc) return a;
    }
    return a;
  }

 private:
  template <class M>
  bool exchange(const M& m, DeployOutcome& out) {
    const DeployAnswer a = exchange_raw(m, out);
    if (!a.answered) {
      fail(out, "no answer from the device");
      return false;
    }
    if constexpr (M::kType == imbrt::link::MsgType::blob_commit) out.running_blob = a.reply.detail;  // ACK or NACK
    if (a.reply.reason != imbrt::link::NackReason::none) {
      refused(out, a);
      return false;
    }
    out.ok = M::kType == imbrt::link::MsgType::blob_commit;
    return true;
  }

  DeployAnswer await_answer(std::uint8_t type, std::uint16_t sequence) {
    DeployAnswer a;
    for (;;) {
      std::byte b;
      while (link_.read(b)) {
        if (rx_.push(b) != imbrt::link::LinkEvent::frame) continue;
        const imbrt::link::RawFrame& f = rx_.frame();
        if (f.header.type != imbrt::link::MsgType::ack && f.header.type != imbrt::link::MsgType::nack) continue;
        if (!imbrt::link::AckMsg::read(f.payload, a.reply)) continue;
        if (a.reply.acked_type != type || a.reply.acked_sequence != sequence) continue;
        if (f.header.type == imbrt::link::MsgType::ack) a.reply.reason = imbrt::link::NackReason::none;
        a.answered = true;
        return a;
      }
      if (!link_.wait_readable(o_.reply_timeout_ms)) return a;
    }
  }

  static DeployOutcome& fail(DeployOutcome& out, std::string what) {
    out.ok = false;
    out.error = std::move(what);
    return out;
  }
  static DeployOutcome& refused(DeployOutcome& out, const DeployAnswer& a) {
    out.ok = false;
    out.reason = a.reply.reason;
    return out;
  }

  Link& link_;
  imbrt::link::LinkSender& tx_;
  imbrt::link::LinkReceiver& rx_;
  DeployOptions o_;
};

}  // namespace imb::hil
