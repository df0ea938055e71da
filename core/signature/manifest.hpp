#pragma once
// The signed manifest of a blob (docs/blob-format.md, "Signed images"): the
// one owner of its layout. A *signed image* is a blob followed by its
// 176-byte manifest; an *unsigned image* is the blob alone. The manifest
// holds the blob's SHA-512, its plant id, its security version and the
// runtime ABI it needs, and an Ed25519 signature over the manifest's first
// 112 bytes (so over the blob through its hash). Both the device (the deploy
// receiver's verify(), the boot choice) and the host (imb blob sign/verify,
// imb deploy, imb hil) split and check images with this file alone.
// Little-endian like the blob (core/base/byte_io.hpp). No crypto here: see
// core/signature/verify_image.hpp.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/base/byte_io.hpp"
#include "core/blob/format.hpp"

namespace imbrt::signature {

inline constexpr std::size_t kPublicKeyBytes = 32;  // Ed25519
inline constexpr std::size_t kSignatureBytes = 64;
inline constexpr std::size_t kHashBytes = 64;  // SHA-512
inline constexpr std::size_t kKeyIdBytes = 8;  // the first bytes of SHA-512(public key)
using PublicKey = std::array<std::uint8_t, kPublicKeyBytes>;
using KeyId = std::array<std::uint8_t, kKeyIdBytes>;

// The runtime interface a blob needs of the firmware that runs it: blob
// format v2 read in place, the three-network control step. A firmware
// refuses a manifest naming another (NACK unsupported).
inline constexpr std::uint32_t kRuntimeAbi = 1;

inline constexpr std::array<std::uint8_t, 4> kMagic = {0x49, 0x4D, 0x42, 0x4D};  // "IMBM"
inline constexpr std::uint16_t kManifestVersion = 1;
inline constexpr std::size_t kManifestBytes = 176;  // a multiple of 8: images stay 8-aligned
inline constexpr std::size_t kPlantIdBytes = 16;

// Field offsets in the manifest.
namespace field {
inline constexpr std::size_t kMagic = 0;             // u8[4] "IMBM"
inline constexpr std::size_t kVersion = 4;           // u16, kManifestVersion
inline constexpr std::size_t kSize = 6;              // u16, kManifestBytes
inline constexpr std::size_t kBlobLength = 8;        // u32, bytes of the blob before the manifest
inline constexpr std::size_t kSecurityVersion = 12;  // u32, anti-rollback counter
inline constexpr std::size_t kRuntimeAbi = 16;       // u32, kRuntimeAbi
inline constexpr std::size_t kReserved = 20;         // u32, zero
inline constexpr std::size_t kPlantId = 24;          // u8[16], the blob's metadata plant_id
inline constexpr std::size_t kKeyId = 40;            // u8[8], which key signed it
inline constexpr std::size_t kBlobHash = 48;         // u8[64], SHA-512 of the blob
inline constexpr std::size_t kSignature = 112;       // u8[64], Ed25519 over bytes [0, 112)
}  // namespace field
inline constexpr std::size_t kSignedBytes = field::kSignature;

struct Manifest {
  std::uint32_t blob_length = 0;
  std::uint32_t security_version = 0;
  std::uint32_t runtime_abi = kRuntimeAbi;
  std::array<std::uint8_t, kPlantIdBytes> plant_id{};
  KeyId key_id{};
  std::array<std::uint8_t, kHashBytes> blob_hash{};
  std::array<std::uint8_t, kSignatureBytes> signature{};
};

// How an image splits, from the blob's own total_size (header offset 8).
enum class ImageKind : std::uint8_t {
  unsigned_blob,  // exactly one blob: no manifest
  signed_blob,    // a blob, then a manifest whose magic, version, size and reserved field are right
  truncated,      // shorter than its blob plus a manifest, or than its blob
  bad_manifest,   // a blob, then 176 bytes that are not a manifest of this blob (or extra bytes)
};

struct ImageParts {
  ImageKind kind = ImageKind::truncated;
  std::span<const std::byte> blob;      // the blob (its header's total_size bytes), if any
  std::span<const std::byte> manifest;  // the manifest's bytes, signed images only
};

inline ImageParts split_image(std::span<const std::byte> image) {
  ImageParts p;
  if (image.size() < blob::kMinSize) return p;
  const std::uint32_t blob_size = le::u32(image, blob::header::kTotalSize);
  if (image.size() < blob_size) return p;
  p.blob = image.first(blob_size);
  const std::size_t rest = image.size() - blob_size;
  if (rest == 0) {
    p.kind = ImageKind::unsigned_blob;
    return p;
  }
  if (rest < kManifestBytes) return p;  // a manifest cut short
  p.kind = ImageKind::bad_manifest;
  if (rest > kManifestBytes) return p;
  const std::span<const std::byte> m = image.subspan(blob_size);
  for (std::size_t i = 0; i < kMagic.size(); ++i)
    if (le::u8(m, field::kMagic + i) != kMagic[i]) return p;
  if (le::u16(m, field::kVersion) != kManifestVersion || le::u16(m, field::kSize) != kManifestBytes ||
      le::u32(m, field::kBlobLength) != blob_size || le::u32(m, field::kReserved) != 0)
    return p;
  p.kind = ImageKind::signed_blob;
  p.manifest = m;
  return p;
}

// The blob of an image that split (signed or unsigned); empty otherwise.
inline std::span<const std::byte> image_blob(std::span<const std::byte> image) {
  const ImageParts p = split_image(image);
  return p.kind == ImageKind::signed_blob || p.kind == ImageKind::unsigned_blob ? p.blob
                                                                               : std::span<const std::byte>{};
}

template <std::size_t N>
void read_bytes(std::span<const std::byte> from, std::size_t at, std::array<std::uint8_t, N>& to) {
  for (std::size_t i = 0; i < N; ++i) to[i] = le::u8(from, at + i);
}

// The fields of a manifest split_image accepted.
inline Manifest read_manifest(std::span<const std::byte> m) {
  Manifest out;
  out.blob_length = le::u32(m, field::kBlobLength);
  out.security_version = le::u32(m, field::kSecurityVersion);
  out.runtime_abi = le::u32(m, field::kRuntimeAbi);
  read_bytes(m, field::kPlantId, out.plant_id);
  read_bytes(m, field::kKeyId, out.key_id);
  read_bytes(m, field::kBlobHash, out.blob_hash);
  read_bytes(m, field::kSignature, out.signature);
  return out;
}

// The manifest's bytes (the signature as given: zero before signing).
inline void write_manifest(const Manifest& in, std::span<std::byte, kManifestBytes> m) {
  for (std::byte& b : m) b = std::byte{0};
  for (std::size_t i = 0; i < kMagic.size(); ++i) le::put_u8(m, field::kMagic + i, kMagic[i]);
  le::put_u16(m, field::kVersion, kManifestVersion);
  le::put_u16(m, field::kSize, static_cast<std::uint16_t>(kManifestBytes));
  le::put_u32(m, field::kBlobLength, in.blob_length);
  le::put_u32(m, field::kSecurityVersion, in.security_version);
  le::put_u32(m, field::kRuntimeAbi, in.runtime_abi);
  const auto put = [&](std::size_t at, std::span<const std::uint8_t> bytes) {
    for (std::size_t i = 0; i < bytes.size(); ++i) le::put_u8(m, at + i, bytes[i]);
  };
  put(field::kPlantId, in.plant_id);
  put(field::kKeyId, in.key_id);
  put(field::kBlobHash, in.blob_hash);
  put(field::kSignature, in.signature);
}

}  // namespace imbrt::signature
