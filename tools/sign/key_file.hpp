#pragma once
// Ed25519 key files of `imb key new` (docs/security.md, "Keys"), modelled on
// MCUboot's imgtool: a private key file (readable by its owner only) and a
// public key file, two text lines each:
//   imbrt ed25519 secret key        imbrt ed25519 public key
//   <128 hex digits>                <64 hex digits>
// The secret key is libsodium's 64 bytes (seed, then public key). The public
// key file is what a firmware build takes (IMBRT_DEPLOY_PUBLIC_KEY,
// cmake/deploy_key.cmake) and what the host checks a signed blob with.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>

#include "core/signature/manifest.hpp"

namespace imb::sign {

struct SecretKey {
  std::array<std::uint8_t, 64> bytes{};
  imbrt::signature::PublicKey public_key() const;
};

// Reads a key file under the input policy; throws cli::FileError naming the
// file and line when it is not one.
SecretKey read_secret_key(const std::string& path);
imbrt::signature::PublicKey read_public_key(const std::string& path);

// A new key pair from the system's random source (libsodium), written
// together (atomic_file.hpp's StagedFiles): the private key file 0600. An
// existing private key file is never replaced (a lost key cannot be made
// again): std::runtime_error naming it.
imbrt::signature::PublicKey write_new_key_pair(const std::filesystem::path& secret_path,
                                               const std::filesystem::path& public_path);

// The folder of the user's deploy key: $IMB_KEY_DIR, else
// ${XDG_CONFIG_HOME:-$HOME/.config}/imbrt (outside every repository and result).
std::filesystem::path default_key_dir();
inline std::filesystem::path default_secret_key() { return default_key_dir() / "deploy.key"; }
inline std::filesystem::path default_public_key() { return default_key_dir() / "deploy.pub"; }

// "1a2b3c4d5e6f7a8b": a key id as printed.
std::string hex(std::span<const std::uint8_t> bytes);

}  // namespace imb::sign
