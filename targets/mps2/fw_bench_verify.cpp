// Instructions the signature check costs on the microcontroller, counted with
// SysTick under QEMU's -icount (scripts/bench_deploy.sh turns ticks into
// instructions): SHA-512 of the trained float blob, the Ed25519 check of its
// manifest, the whole check_image (core/signature/verify_image.hpp), and a
// whole signed deploy through the deploy receiver on RAM slots (BLOB_BEGIN,
// the chunks, BLOB_COMMIT: the device's work, the UART's bytes aside; the
// target's own check is the blob's validation, which every plant's target
// starts with). The signed image and its key are made at build time with a
// throwaway key.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "blob_trained_float.h"
#include "core/link/messages.hpp"
#include "core/signature/verify_image.hpp"
#include "core/blob/blob_reader.hpp"
#include "targets/mps2/blob_slots.hpp"
#include "targets/mps2/deploy_receiver.hpp"
#include "targets/mps2/semihosting.hpp"
#include "targets/mps2/systick.hpp"

extern const unsigned char bench_signed[];
extern const unsigned int bench_signed_len;
extern const unsigned char bench_public_key[];  // the .pub file's text
extern const unsigned int bench_public_key_len;
extern "C" std::byte __imbrt_blob_slots_start[];  // mps2.ld
extern "C" const char __imbrt_blob_slots_size[];

namespace {

int hex_digit(unsigned char c) { return c <= '9' ? c - '0' : c - 'a' + 10; }

imbrt::signature::PublicKey parse_key() {
  imbrt::signature::PublicKey k{};
  unsigned int at = 0;
  while (at < bench_public_key_len && bench_public_key[at] != '\n') ++at;  // line 1
  for (std::size_t i = 0; i < k.size(); ++i)
    k[i] = static_cast<std::uint8_t>(hex_digit(bench_public_key[at + 1 + 2 * i]) * 16 +
                                     hex_digit(bench_public_key[at + 2 + 2 * i]));
  return k;
}

template <class M, class R>
imbrt::link::NackReason send(R& receiver, const M& m, std::uint16_t& sequence) {
  std::array<std::byte, imbrt::link::kMaxPayloadBytes> storage{};
  imbrt::link::RawFrame f;
  f.header.type = M::kType;
  f.header.sequence = ++sequence;
  f.payload = std::span<const std::byte>(storage.data(), m.write(storage));
  return receiver.on_frame(f).reason;
}

// DeployReceiver's Target: a blob that validates; activation does nothing.
struct ValidatingTarget {
  std::span<const std::byte> built_in;
  imbrt::link::NackReason check(std::span<const std::byte> blob) const {
    imbrt::BlobSummary summary;
    return imbrt::validate_blob(blob, summary) == imbrt::Status::ok ? imbrt::link::NackReason::none
                                                                     : imbrt::link::NackReason::bad_shape;
  }
  void activate(std::span<const std::byte>) {}
  std::span<const std::byte> builtin() const { return built_in; }
};

}  // namespace

int main() {
  const std::span<const std::byte> image{reinterpret_cast<const std::byte*>(bench_signed), bench_signed_len};
  const std::span<const std::byte> builtin{reinterpret_cast<const std::byte*>(blob_trained_float),
                                           blob_trained_float_len};
  const imbrt::signature::PublicKey key = parse_key();
  const imbrt::signature::ImageParts parts = imbrt::signature::split_image(image);
  const imbrt::signature::Manifest m = imbrt::signature::read_manifest(parts.manifest);
  volatile int sink = 0;
  mps2::report_ticks("baseline", mps2::ticks_for([&] { sink = sink + 1; }));
  mps2::report_ticks("sha512_blob", mps2::ticks_for([&] {
           unsigned char h[64];
           crypto_hash_sha512(h, reinterpret_cast<const unsigned char*>(parts.blob.data()), parts.blob.size());
           sink = sink + h[0];
         }));
  mps2::report_ticks("ed25519_verify_manifest", mps2::ticks_for([&] {
           sink = sink + crypto_sign_ed25519_verify_detached(m.signature.data(),
                                                             reinterpret_cast<const unsigned char*>(parts.manifest.data()),
                                                             imbrt::signature::kSignedBytes, key.data());
         }));
  imbrt::signature::Verdict verdict{};
  mps2::report_ticks("check_image", mps2::ticks_for([&] {
           verdict = imbrt::signature::check_image(image, imbrt::signature::TrustPolicy{&key, false, 0}).verdict;
         }));
  if (verdict != imbrt::signature::Verdict::ok) {
    mps2::write("fw_bench_verify: the signed image does not verify\n");
    return 1;
  }
  using Target = ValidatingTarget;
  Target target{builtin};
  const std::span<std::byte> region(__imbrt_blob_slots_start, reinterpret_cast<std::size_t>(__imbrt_blob_slots_size));
  for (std::byte& b : region) b = std::byte{0};
  imbrt::deploy::BlobSlots slots(region);
  imbrt::deploy::DeployReceiver<Target> receiver(slots, target, imbrt::deploy::DeployTrust{&key, false});
  std::uint16_t sequence = 0;
  const std::uint32_t crc = imbrt::crc32(image);
  // Twice: the second deploy also finds a committed slot to verify (rollback target, staging choice).
  for (const char* name : {"deploy_first", "deploy_second"}) {
    imbrt::link::NackReason last = imbrt::link::NackReason::none;
    const std::uint32_t ticks = mps2::ticks_for([&] {
      last = send(receiver, imbrt::link::BlobBeginMsg{static_cast<std::uint32_t>(image.size()), crc}, sequence);
      for (std::size_t at = 0; at < image.size() && last == imbrt::link::NackReason::none;
           at += imbrt::link::kMaxChunkData) {
        imbrt::link::BlobChunkMsg c;
        c.offset = static_cast<std::uint32_t>(at);
        c.data = image.subspan(at, std::min(imbrt::link::kMaxChunkData, image.size() - at));
        c.chunk_crc = imbrt::crc32(c.data);
        last = send(receiver, c, sequence);
      }
      if (last == imbrt::link::NackReason::none)
        last = send(receiver, imbrt::link::BlobCommitMsg{static_cast<std::uint32_t>(image.size()), crc}, sequence);
    });
    if (last != imbrt::link::NackReason::none) {
      mps2::write("fw_bench_verify: the signed deploy was refused: ");
      mps2::write(imbrt::link::to_string(last));
      mps2::write("\n");
      return 1;
    }
    mps2::report_ticks(name, ticks);
  }
  return sink == 12345 ? 3 : 0;
}
