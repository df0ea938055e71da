// Signing and the host's check of images before a deploy.
#include "tools/sign/host_image.hpp"

#include <sodium.h>

#include <filesystem>
#include <stdexcept>

#include "core/signature/verify_image.hpp"
#include "tools/blob/blob_codec.hpp"
#include "tools/common/cli_error.hpp"
#include "tools/common/input_file.hpp"

namespace imb::sign {
namespace {

std::span<const std::byte> as_bytes(std::span<const std::uint8_t> b) {
  return {reinterpret_cast<const std::byte*>(b.data()), b.size()};
}

}  // namespace

std::vector<std::uint8_t> sign_blob(std::span<const std::uint8_t> blob, const SecretKey& key,
                                    std::uint32_t security_version) {
  using namespace imbrt::signature;
  const ImageParts parts = split_image(as_bytes(blob));
  if (parts.kind == ImageKind::signed_blob) throw std::runtime_error("already signed: sign the blob itself");
  if (parts.kind != ImageKind::unsigned_blob) throw std::runtime_error("not a blob (its size is not its total_size)");
  HostBlob check;
  if (const imbrt::Status s = decode_blob(blob, check); s != imbrt::Status::ok)
    throw std::runtime_error(std::string("not a valid blob (") + imbrt::to_string(s) + ")");
  Manifest m;
  m.blob_length = static_cast<std::uint32_t>(blob.size());
  m.security_version = security_version;
  m.runtime_abi = kRuntimeAbi;
  for (std::size_t i = 0; i < m.plant_id.size(); ++i) m.plant_id[i] = blob[imbrt::blob::kHeaderSize + i];
  const PublicKey pk = key.public_key();
  m.key_id = key_id_of(pk);
  crypto_hash_sha512(m.blob_hash.data(), blob.data(), blob.size());
  std::vector<std::uint8_t> image(blob.begin(), blob.end());
  image.resize(blob.size() + kManifestBytes);
  const std::span<std::byte, kManifestBytes> manifest(reinterpret_cast<std::byte*>(image.data() + blob.size()),
                                                      kManifestBytes);
  write_manifest(m, manifest);
  crypto_sign_ed25519_detached(m.signature.data(), nullptr, reinterpret_cast<const unsigned char*>(manifest.data()),
                             kSignedBytes, key.bytes.data());
  write_manifest(m, manifest);
  return image;
}

DeployImage load_deploy_image(const std::string& path, const std::string& public_key_path) {
  using namespace imbrt::signature;
  DeployImage out;
  out.bytes = read_input_bytes(path, input_kind::kImage);
  const ImageParts parts = split_image(as_bytes(out.bytes));
  out.is_signed = parts.kind == ImageKind::signed_blob;
  std::optional<PublicKey> key;
  std::string key_path = public_key_path;
  if (out.is_signed) {
    if (key_path.empty() && std::filesystem::exists(default_public_key())) key_path = default_public_key().string();
    if (key_path.empty())
      throw std::runtime_error(path + ": signed blob, and no public key to check it (--key PUBLIC, or " +
                               default_public_key().string() + ")");
    key = read_public_key(key_path);
  }
  const ImageCheck c = check_image(as_bytes(out.bytes), TrustPolicy{key ? &*key : nullptr, true, 0});
  if (c.verdict != Verdict::ok)
    throw std::runtime_error(path + ": refused: " + to_string(c.verdict) + (out.is_signed ? " (key " + key_path + ")" : ""));
  out.blob.assign(out.bytes.begin(), out.bytes.begin() + static_cast<std::ptrdiff_t>(c.blob.size()));
  out.security_version = c.security_version;
  if (out.is_signed) out.signer = hex(read_manifest(parts.manifest).key_id);
  return out;
}

std::string describe(const DeployImage& image) {
  if (!image.is_signed) return "unsigned (only a development firmware accepts it)";
  return "signed (security version " + std::to_string(image.security_version) + ", key id " + image.signer + ")";
}

}  // namespace imb::sign
