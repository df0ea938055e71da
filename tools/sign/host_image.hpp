#pragma once
// The host's side of signed images (core/signature/manifest.hpp): signing a
// blob, and loading a blob or signed blob for deployment with the same check
// the device makes (core/signature/verify_image.hpp), so a blob the device
// would refuse for its signature is refused before anything is sent.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/signature/manifest.hpp"
#include "tools/sign/key_file.hpp"

namespace imb::sign {

// `blob` (a valid blob, not already signed) followed by its manifest, signed with `key`.
std::vector<std::uint8_t> sign_blob(std::span<const std::uint8_t> blob, const SecretKey& key,
                                    std::uint32_t security_version);

// An image read for deployment: its bytes as sent, and what it is.
struct DeployImage {
  std::vector<std::uint8_t> bytes;  // the whole image (blob, then the manifest if signed)
  std::vector<std::uint8_t> blob;   // the blob alone
  bool is_signed = false;
  std::uint32_t security_version = 0;
  std::string signer;  // the key id, hex (signed images)
};

// Reads `path` (input policy: a blob or signed blob) and checks it: a signed
// image against `public_key_path` (empty: the default key's deploy.pub, when
// it exists; a signed image with no key to check it is refused). An unsigned
// blob passes (only a development firmware takes it; the caller says so).
// Throws std::runtime_error naming the file and the reason otherwise.
DeployImage load_deploy_image(const std::string& path, const std::string& public_key_path);

// The blob of a blob or signed blob file, checked as load_deploy_image does
// with the default key: what every reader of a deployable blob takes (imb hil).
inline std::vector<std::uint8_t> read_deployable_blob(const std::string& path) {
  return load_deploy_image(path, "").blob;
}

// One line for the user: "signed (security version 3, key 1a2b…)" or "unsigned".
std::string describe(const DeployImage& image);

}  // namespace imb::sign
