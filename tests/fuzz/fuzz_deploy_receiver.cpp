// libFuzzer target: the device end of a deploy (targets/mps2/deploy_receiver.hpp)
// over a small three-slot region (three 416-byte slots), fed arbitrary sequences of
// BLOB_BEGIN / BLOB_CHUNK / BLOB_COMMIT / ROLLBACK / query frames (well-formed
// or not, right CRCs or not), session ends, and power losses, each of which
// may tear the last operation's writes at any byte (the slots are written in
// ascending address order). The target's "validation" is a cheap stand-in
// for the cart-pole's: at least 8 bytes, a CRC-32 trailer over the rest (so
// blob_identity names a blob), first byte below 0xF0 (else bad_plant); its
// blobs carry their size at offset 8 like real ones, so the signature path
// (core/signature/) runs for real: images are sent unsigned, signed with the
// firmware's key at a fuzzed security version, signed with another key, or
// signed and then altered, to a release or a development firmware.
// Invariants:
//   - every committed slot the region holds passes the validation;
//   - the running blob changes only on an ACKed commit or rollback; a commit
//     ACK switches to a blob whose length and CRC are the commit's;
//   - every answer to a BLOB_COMMIT names the running blob (its identity);
//   - a frame that does not switch leaves the rollback target (the slot a
//     ROLLBACK would switch to) that same slot with the same bytes;
//   - the running slot's bytes are the running blob's, and the slot a boot
//     would pick is the running one;
//   - after a power loss the target boots the blob running before the last
//     operation or, if that operation was torn, the one after it: nothing else;
//   - a commit is ACKed only for an image the signature check accepts (on a
//     release firmware: signed by the key, at or above the stored minimum);
//   - the stored minimum security version never decreases, power losses included.
#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <vector>

#include "core/base/byte_io.hpp"
#include "core/base/crc32.hpp"
#include "targets/mps2/blob_slots.hpp"
#include "targets/mps2/deploy_receiver.hpp"

#include <sodium.h>

namespace {

using namespace imbrt;
using Bytes = std::vector<std::byte>;
using link::NackReason;

void require(bool ok) {
  if (!ok) std::abort();
}

NackReason stand_in_check(std::span<const std::byte> b) {
  if (b.size() < 8) return NackReason::truncated;
  if (crc32(b.first(b.size() - 4)) != le::u32(b, b.size() - 4)) return NackReason::bad_blob_crc;
  return static_cast<std::uint8_t>(b[0]) >= 0xF0 ? NackReason::bad_plant : NackReason::none;
}

// Makes `b` a blob by the stand-in's rule (its last 4 bytes the CRC of the rest).
void seal_blob(Bytes& b) {
  if (b.size() < 8) return;
  le::put_u32(std::span<std::byte>(b), b.size() - 4, crc32(std::span<const std::byte>(b).first(b.size() - 4)));
}

const Bytes& builtin_blob() {
  static const Bytes b = [] {
    Bytes x(16, std::byte{0x42});
    seal_blob(x);
    return x;
  }();
  return b;
}

struct StandInTarget {
  Bytes active = builtin_blob();
  int activations = 0;
  NackReason check(std::span<const std::byte> b) const { return stand_in_check(b); }
  void activate(std::span<const std::byte> b) {
    require(check(b) == NackReason::none);  // the receiver's contract: only after check said none
    active.assign(b.begin(), b.end());
    ++activations;
  }
  std::span<const std::byte> builtin() const { return builtin_blob(); }
};

using Receiver = deploy::DeployReceiver<StandInTarget>;
constexpr std::size_t kRegionBytes = 3 * (deploy::SlotHeader::kBytes + 416);
constexpr std::size_t kMinBlob = blob::kMinSize;  // split_image's smallest blob

// The firmware's key and another one, from fixed seeds (reproducible runs).
struct Keys {
  signature::PublicKey pub{}, other_pub{};
  std::array<unsigned char, 64> secret{}, other_secret{};
  Keys() {
    std::array<unsigned char, 32> seed{};
    seed.fill(1);
    crypto_sign_seed_keypair(pub.data(), secret.data(), seed.data());
    seed.fill(2);
    crypto_sign_seed_keypair(other_pub.data(), other_secret.data(), seed.data());
  }
};
const Keys& keys() {
  static const Keys k;
  return k;
}

// `blob`, then its manifest signed with `secret` (whose public half is `pub`), libsodium's Ed25519.
void append_signed_manifest(Bytes& blob, std::uint32_t version, const signature::PublicKey& pub,
                            const std::array<unsigned char, 64>& secret) {
  signature::Manifest m;
  m.blob_length = static_cast<std::uint32_t>(blob.size());
  m.security_version = version;
  for (std::size_t i = 0; i < m.plant_id.size(); ++i) m.plant_id[i] = static_cast<std::uint8_t>(blob[blob::kHeaderSize + i]);
  m.key_id = signature::key_id_of(pub);
  crypto_hash_sha512(m.blob_hash.data(), reinterpret_cast<const unsigned char*>(blob.data()), blob.size());
  const std::size_t at = blob.size();
  blob.resize(at + signature::kManifestBytes);
  const std::span<std::byte, signature::kManifestBytes> out(blob.data() + at, signature::kManifestBytes);
  signature::write_manifest(m, out);
  crypto_sign_ed25519_detached(m.signature.data(), nullptr, reinterpret_cast<const unsigned char*>(out.data()),
                               signature::kSignedBytes, secret.data());
  signature::write_manifest(m, out);
}

// A frame of `type` with `payload` (RawFrame only points at it).
struct Frame {
  link::RawFrame raw;
  std::array<std::byte, 300> storage{};
  template <class M>
  explicit Frame(const M& m, std::uint16_t sequence) {
    raw.header.type = M::kType;
    raw.header.sequence = sequence;
    raw.payload = std::span<const std::byte>(storage.data(), m.write(storage));
  }
};

class Harness {
 public:
  explicit Harness(FuzzedDataProvider& in) : in_(in), region_(kRegionBytes), slots_(region_) {
    development_ = in_.ConsumeBool();
    boot();
  }

  void step() {
    const Bytes before_region = region_;
    const Bytes before_active = target_->active;
    const std::uint32_t floor_before = slots_.security_floor();
    switch (in_.ConsumeIntegralInRange<int>(0, 5)) {
      case 0: send(begin_message()); break;
      case 1: send(chunk_message()); break;
      case 2: send(commit_message()); break;
      case 3: send(link::BlobCommitMsg{0xFFFFFFFFu, in_.ConsumeIntegral<std::uint32_t>()}); break;  // which blob runs?
      case 4: receiver_->abandon(); break;
      default: send_malformed(); break;
    }
    check_state();
    if (in_.ConsumeIntegralInRange<int>(0, 7) == 0) power_loss(before_region, before_active);
    require(slots_.security_floor() >= floor_before);
  }

 private:
  link::BlobBeginMsg begin_message() {
    const int kind = in_.ConsumeIntegralInRange<int>(0, 4);  // raw, unsigned, signed, other key, altered
    const std::size_t n = kind == 0 ? in_.ConsumeIntegralInRange<std::size_t>(0, slots_.capacity() + 8)
                                    : in_.ConsumeIntegralInRange<std::size_t>(kMinBlob, kMinBlob + 48);
    intended_ = in_.ConsumeBytes<std::byte>(n);
    intended_.resize(n, std::byte{0});
    if (kind > 0) le::put_u32(std::span<std::byte>(intended_), blob::header::kTotalSize, static_cast<std::uint32_t>(n));
    if (kind > 0 || in_.ConsumeBool()) seal_blob(intended_);
    if (kind >= 2) {
      const std::uint32_t version = in_.ConsumeIntegralInRange<std::uint32_t>(0, 4);
      const bool other = kind == 3;
      append_signed_manifest(intended_, version, other ? keys().other_pub : keys().pub,
                             other ? keys().other_secret : keys().secret);
      if (kind == 4 && !intended_.empty()) {  // altered after signing: any byte
        const std::size_t at = in_.ConsumeIntegralInRange<std::size_t>(0, intended_.size() - 1);
        intended_[at] ^= std::byte{static_cast<std::uint8_t>(in_.ConsumeIntegralInRange<int>(1, 255))};
      }
    }
    link::BlobBeginMsg m;
    m.total_length = in_.ConsumeBool() ? static_cast<std::uint32_t>(n) : in_.ConsumeIntegral<std::uint32_t>();
    m.blob_crc = in_.ConsumeBool() ? crc32(std::span<const std::byte>(intended_)) : in_.ConsumeIntegral<std::uint32_t>();
    return m;
  }

  // Chunk data is kept in chunk_data_ (the message points at it).
  link::BlobChunkMsg chunk_message() {
    link::BlobChunkMsg m;
    m.offset = in_.ConsumeBool() ? next_offset_ : in_.ConsumeIntegralInRange<std::uint32_t>(0, kRegionBytes);
    const std::size_t n = in_.ConsumeIntegralInRange<std::size_t>(1, 48);
    if (in_.ConsumeBool() && m.offset < intended_.size()) {
      const std::size_t k = std::min(n, intended_.size() - m.offset);
      chunk_data_.assign(intended_.begin() + m.offset, intended_.begin() + m.offset + k);
    } else {
      chunk_data_ = in_.ConsumeBytes<std::byte>(n);
      if (chunk_data_.empty()) chunk_data_.push_back(std::byte{0});
    }
    m.data = chunk_data_;
    m.chunk_crc = in_.ConsumeBool() ? crc32(m.data) : in_.ConsumeIntegral<std::uint32_t>();
    return m;
  }

  link::BlobCommitMsg commit_message() {
    if (in_.ConsumeBool()) return link::BlobCommitMsg{0, 0};  // ROLLBACK
    link::BlobCommitMsg m;
    m.total_length = in_.ConsumeBool() ? static_cast<std::uint32_t>(intended_.size()) : in_.ConsumeIntegral<std::uint32_t>();
    m.blob_crc = in_.ConsumeBool() ? crc32(std::span<const std::byte>(intended_)) : in_.ConsumeIntegral<std::uint32_t>();
    return m;
  }

  void send_malformed() {
    Frame f(link::BlobCommitMsg{}, ++sequence_);
    static constexpr link::MsgType kTypes[] = {link::MsgType::blob_begin, link::MsgType::blob_chunk,
                                               link::MsgType::blob_commit, link::MsgType::heartbeat};
    f.raw.header.type = kTypes[in_.ConsumeIntegralInRange<int>(0, 3)];
    const Bytes payload = in_.ConsumeBytes<std::byte>(in_.ConsumeIntegralInRange<std::size_t>(0, 40));
    std::copy(payload.begin(), payload.end(), f.storage.begin());
    f.raw.payload = std::span<const std::byte>(f.storage.data(), payload.size());
    answer_and_check(f.raw);
  }

  template <class M>
  void send(const M& m) {
    Frame f(m, ++sequence_);
    if (f.raw.payload.empty()) return;  // a message its writer refuses (an empty chunk) never reaches the wire
    answer_and_check(f.raw);
  }

  void answer_and_check(const link::RawFrame& f) {
    const Bytes active_before = target_->active;
    const int activations_before = target_->activations;
    const int keep_before = receiver_->rollback_target();
    const Bytes keep_bytes = blob_of(keep_before);
    const std::uint32_t floor_before = slots_.security_floor();
    const deploy::DeployReply r = receiver_->on_frame(f);
    require(r.acked_type == f.header.type && r.acked_sequence == f.header.sequence);
    const bool switched = f.header.type == link::MsgType::blob_commit && r.reason == NackReason::none;
    if (!switched) require(target_->active == active_before && target_->activations == activations_before);
    if (!switched) require(receiver_->rollback_target() == keep_before && blob_of(keep_before) == keep_bytes);
    if (f.header.type == link::MsgType::blob_commit) {
      require(r.detail == deploy::blob_identity(target_->active));
      link::BlobCommitMsg m;
      if (switched && link::decode_message(f, m) == link::DecodeStatus::ok && !link::is_rollback(m.total_length, m.blob_crc))
        require(running_image().size() == m.total_length && crc32(running_image()) == m.blob_crc &&
                image_accepted(running_image(), floor_before));
    }
    if (f.header.type == link::MsgType::blob_chunk && r.reason == NackReason::none) next_offset_ = r.detail;
    if (f.header.type == link::MsgType::blob_begin && r.reason == NackReason::none) next_offset_ = 0;
  }

  // The image (blob and manifest) the running slot holds; the built-in blob.
  std::span<const std::byte> running_image() const {
    const int s = receiver_->running_slot();
    return s >= 0 ? slots_.slot(s) : target_->builtin();
  }

  // What the firmware may accept, by the signature check alone.
  bool image_accepted(std::span<const std::byte> image, std::uint32_t floor) const {
    const signature::ImageCheck c =
        signature::check_image(image, signature::TrustPolicy{&keys().pub, development_, floor});
    return c.verdict == signature::Verdict::ok && stand_in_check(c.blob) == NackReason::none;
  }

  Bytes blob_of(int slot) const {
    const std::span<const std::byte> b = slot >= 0 ? slots_.slot(slot) : target_->builtin();
    return Bytes(b.begin(), b.end());
  }

  void check_state() const {
    for (int i = 0; i < slots_.slot_count(); ++i) {
      const std::span<const std::byte> b = slots_.slot(i);
      if (!b.empty()) require(image_accepted(b, 0));  // committed: passed the check (the minimum may have risen since)
    }
    const int running = receiver_->running_slot();
    const std::span<const std::byte> stored = receiver_->running_blob();
    require(std::equal(stored.begin(), stored.end(), target_->active.begin(), target_->active.end()));
    require(deploy::select_boot_slot(slots_, [&](std::span<const std::byte> b) {
              return receiver_->verify(b) == NackReason::none;
            }) == running);
  }

  // The power goes during the last operation (its writes kept up to a byte) or after it.
  void power_loss(const Bytes& before_region, const Bytes& before_active) {
    const Bytes after_active = target_->active;
    const bool torn = in_.ConsumeBool();
    if (torn) {
      const std::size_t cut = in_.ConsumeIntegralInRange<std::size_t>(0, kRegionBytes);
      std::copy(before_region.begin() + static_cast<std::ptrdiff_t>(cut), before_region.end(),
                region_.begin() + static_cast<std::ptrdiff_t>(cut));
    }
    boot();
    if (torn)
      require(target_->active == before_active || target_->active == after_active);
    else
      require(target_->active == after_active);
    check_state();
  }

  void boot() {
    target_.emplace();
    receiver_.emplace(slots_, *target_, deploy::DeployTrust{&keys().pub, development_});  // the firmware's boot
    next_offset_ = 0;
  }

  FuzzedDataProvider& in_;
  Bytes region_;
  deploy::BlobSlots slots_;
  std::optional<StandInTarget> target_;
  std::optional<Receiver> receiver_;
  Bytes intended_, chunk_data_;
  std::uint32_t next_offset_ = 0;
  std::uint16_t sequence_ = 0;
  bool development_ = false;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  Harness h(in);
  while (in.remaining_bytes() > 0) h.step();
  return 0;
}
