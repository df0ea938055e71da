#pragma once
// Checks an image (manifest.hpp) against the key a firmware or host trusts:
// the one place that decides whether an image may be deployed, on the
// device (DeployReceiver::verify, the boot choice) and on the host (imb blob
// verify, imb deploy, imb hil). The cryptography is libsodium's
// (crypto_sign_ed25519_verify_detached, crypto_hash_sha512): on the host
// Debian's libsodium-dev, on the firmware the same sources from Debian's
// source package (cmake/libsodium_verify.cmake). Nothing here allocates.
// Order of the checks: the manifest's form, then who signed it (key id,
// hash, signature), and only then what it claims (plant, ABI, version), so a
// forged claim is always reported as a bad signature.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include <sodium/crypto_hash_sha512.h>
#include <sodium/crypto_sign_ed25519.h>
#include <sodium/crypto_verify_64.h>

#include "core/blob/format.hpp"
#include "core/signature/manifest.hpp"

namespace imbrt::signature {

enum class Verdict : std::uint8_t {
  ok,
  unsigned_refused,  // no manifest, and unsigned images are not accepted (release firmware)
  truncated,         // the image is shorter than its blob (plus a manifest)
  bad_manifest,      // the bytes after the blob are not a manifest of it
  wrong_key,         // signed, but not by the trusted key (its key id differs)
  bad_signature,     // the blob's hash or the signature does not match: forged or corrupted
  wrong_plant,       // the manifest's plant id is not the blob's
  wrong_abi,         // the manifest needs another runtime ABI
  old_version,       // the security version is below the minimum (anti-rollback)
};

constexpr const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::ok: return "ok";
    case Verdict::unsigned_refused: return "unsigned blob refused";
    case Verdict::truncated: return "truncated";
    case Verdict::bad_manifest: return "bad manifest";
    case Verdict::wrong_key: return "signed with another key";
    case Verdict::bad_signature: return "bad signature";
    case Verdict::wrong_plant: return "manifest plant id differs from the blob's";
    case Verdict::wrong_abi: return "runtime ABI not supported";
    case Verdict::old_version: return "security version below the minimum";
  }
  return "?";
}

// What the checker trusts: a key (or none: signed images are then refused
// wrong_key), whether unsigned images pass (development firmware only), and
// the lowest security version still accepted.
struct TrustPolicy {
  const PublicKey* key = nullptr;
  bool allow_unsigned = false;
  std::uint32_t min_security_version = 0;
};

struct ImageCheck {
  Verdict verdict = Verdict::truncated;
  std::span<const std::byte> blob;    // set when the image split (whatever the verdict)
  bool is_signed = false;
  std::uint32_t security_version = 0;  // unsigned images: 0
};

inline KeyId key_id_of(const PublicKey& key) {
  unsigned char h[crypto_hash_sha512_BYTES];
  crypto_hash_sha512(h, key.data(), key.size());
  KeyId id{};
  std::memcpy(id.data(), h, id.size());
  return id;
}

inline ImageCheck check_image(std::span<const std::byte> image, const TrustPolicy& trust) {
  ImageCheck c;
  const ImageParts parts = split_image(image);
  c.blob = parts.blob;
  if (parts.kind == ImageKind::truncated) return c;
  c.verdict = Verdict::bad_manifest;
  if (parts.kind == ImageKind::bad_manifest) return c;
  if (parts.kind == ImageKind::unsigned_blob) {
    c.verdict = trust.allow_unsigned ? Verdict::ok : Verdict::unsigned_refused;
    return c;
  }
  c.is_signed = true;
  const Manifest m = read_manifest(parts.manifest);
  c.security_version = m.security_version;
  c.verdict = Verdict::wrong_key;
  if (trust.key == nullptr || m.key_id != key_id_of(*trust.key)) return c;
  c.verdict = Verdict::bad_signature;
  unsigned char hash[crypto_hash_sha512_BYTES];
  crypto_hash_sha512(hash, reinterpret_cast<const unsigned char*>(parts.blob.data()), parts.blob.size());
  if (crypto_verify_64(hash, m.blob_hash.data()) != 0) return c;
  if (crypto_sign_ed25519_verify_detached(m.signature.data(),
                                          reinterpret_cast<const unsigned char*>(parts.manifest.data()),
                                          kSignedBytes, trust.key->data()) != 0)
    return c;
  c.verdict = Verdict::wrong_plant;
  const std::size_t plant_at = blob::kHeaderSize;  // the metadata's first field
  if (std::memcmp(parts.blob.data() + plant_at, m.plant_id.data(), m.plant_id.size()) != 0) return c;
  c.verdict = Verdict::wrong_abi;
  if (m.runtime_abi != kRuntimeAbi) return c;
  c.verdict = m.security_version < trust.min_security_version ? Verdict::old_version : Verdict::ok;
  return c;
}

}  // namespace imbrt::signature
