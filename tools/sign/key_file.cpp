// Key files: parsing under the input policy, writing under the output policy.
#include "tools/sign/key_file.hpp"

#include <sodium.h>

#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "tools/common/atomic_file.hpp"
#include "tools/common/cli_error.hpp"
#include "tools/common/input_file.hpp"

namespace imb::sign {
namespace {

constexpr const char* kSecretHeader = "imbrt ed25519 secret key";
constexpr const char* kPublicHeader = "imbrt ed25519 public key";

void init_sodium() {
  if (sodium_init() < 0) throw std::runtime_error("libsodium failed to initialise");
}

// The second line's hex digits as N bytes; the first line must be `header`.
template <std::size_t N>
std::array<std::uint8_t, N> read_key_lines(const std::string& path, const char* header) {
  const std::string text = read_input_file(path, input_kind::kKeyFile);
  const std::size_t end1 = text.find('\n');
  if (end1 == std::string::npos || text.compare(0, end1, header) != 0)
    throw cli::FileError(path, path + ":1: not a key file of imb key new (expected \"" + header + "\")");
  std::string line = text.substr(end1 + 1);
  if (!line.empty() && line.back() == '\n') line.pop_back();
  std::array<std::uint8_t, N> out{};
  std::size_t got = 0;
  if (line.size() != 2 * N || sodium_hex2bin(out.data(), N, line.data(), line.size(), nullptr, &got, nullptr) != 0 ||
      got != N)
    throw cli::FileError(path, path + ":2: expected " + std::to_string(2 * N) + " hex digits");
  return out;
}

}  // namespace

imbrt::signature::PublicKey SecretKey::public_key() const {
  imbrt::signature::PublicKey pk{};
  crypto_sign_ed25519_sk_to_pk(pk.data(), bytes.data());
  return pk;
}

std::string hex(std::span<const std::uint8_t> bytes) {
  std::string out(2 * bytes.size() + 1, '\0');
  sodium_bin2hex(out.data(), out.size(), bytes.data(), bytes.size());
  out.pop_back();
  return out;
}

SecretKey read_secret_key(const std::string& path) {
  init_sodium();
  SecretKey k;
  k.bytes = read_key_lines<64>(path, kSecretHeader);
  // The public half must be the seed's: a file edited by hand signs nothing wrong.
  unsigned char pk[crypto_sign_PUBLICKEYBYTES], sk[crypto_sign_SECRETKEYBYTES];
  crypto_sign_seed_keypair(pk, sk, k.bytes.data());
  const bool consistent = std::memcmp(sk, k.bytes.data(), sizeof sk) == 0;
  sodium_memzero(sk, sizeof sk);
  if (!consistent) throw cli::FileError(path, path + ":2: the public half does not belong to the seed");
  return k;
}

imbrt::signature::PublicKey read_public_key(const std::string& path) {
  init_sodium();
  return read_key_lines<32>(path, kPublicHeader);
}

imbrt::signature::PublicKey write_new_key_pair(const std::filesystem::path& secret_path,
                                               const std::filesystem::path& public_path) {
  init_sodium();
  std::error_code ec;
  if (std::filesystem::symlink_status(secret_path, ec).type() != std::filesystem::file_type::not_found)
    throw std::runtime_error("cannot write " + secret_path.string() +
                             ": it exists; a key is never replaced (remove it first, or choose another name)");
  SecretKey k;
  imbrt::signature::PublicKey pk{};
  crypto_sign_keypair(pk.data(), k.bytes.data());
  std::string secret_text = std::string(kSecretHeader) + "\n" + hex(k.bytes) + "\n";
  StagedFiles files;
  files.write(secret_path, secret_text, FileAccess::owner_only);
  files.write(public_path, std::string(kPublicHeader) + "\n" + hex(pk) + "\n");
  files.commit();
  sodium_memzero(secret_text.data(), secret_text.size());
  sodium_memzero(k.bytes.data(), k.bytes.size());
  return pk;
}

std::filesystem::path default_key_dir() {
  if (const char* d = std::getenv("IMB_KEY_DIR"); d != nullptr && *d != '\0') return d;
  if (const char* x = std::getenv("XDG_CONFIG_HOME"); x != nullptr && *x != '\0')
    return std::filesystem::path(x) / "imbrt";
  const char* home = std::getenv("HOME");
  if (home == nullptr || *home == '\0') throw std::runtime_error("no key folder: set IMB_KEY_DIR or HOME");
  return std::filesystem::path(home) / ".config" / "imbrt";
}

}  // namespace imb::sign
