// Registers `imb key new`, `imb blob sign` and `imb blob verify` (docs/cli.md,
// docs/security.md), modelled on MCUboot's imgtool keygen/sign/verify.
#include <sys/stat.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "core/signature/verify_image.hpp"
#include "tools/blob/blob_codec.hpp"
#include "tools/common/atomic_file.hpp"
#include "tools/common/cli_error.hpp"
#include "tools/common/input_file.hpp"
#include "tools/common/number_option.hpp"
#include "tools/imb/commands.hpp"
#include "tools/sign/host_image.hpp"
#include "tools/sign/key_file.hpp"

namespace imb {
namespace {

namespace fs = std::filesystem;

struct KeyNewOptions {
  std::string secret;  // default: the default key folder's deploy.key
  std::string public_key;
};
struct SignOptions {
  std::string in, out, key;
  std::uint32_t security_version = 0;
};
struct VerifyOptions {
  std::string image, key;
  std::uint32_t min_version = 0;
};

// The key folder, created owner-only if missing (it holds the private key).
void ensure_key_folder(const fs::path& dir) {
  if (dir.empty() || fs::exists(dir)) return;
  const std::vector<fs::path> created = create_output_folders(dir);
  for (const fs::path& f : created) ::chmod(f.c_str(), 0700);
}

int run_key_new(const KeyNewOptions& o) {
  const fs::path secret = o.secret.empty() ? sign::default_secret_key() : fs::path(o.secret);
  // The default pair is deploy.key and deploy.pub (what imb deploy and imb blob verify look for).
  const fs::path pub = !o.public_key.empty() ? fs::path(o.public_key)
                       : o.secret.empty()    ? sign::default_public_key()
                                             : fs::path(secret.string() + ".pub");
  if (o.secret.empty() && o.public_key.empty()) ensure_key_folder(secret.parent_path());
  const imbrt::signature::PublicKey pk = sign::write_new_key_pair(secret, pub);
  std::printf("wrote %s (private key, mode 0600: keep it off the device, out of repositories and results)\n",
              secret.c_str());
  std::printf("wrote %s (public key %s, key id %s: build it into the firmware, IMBRT_DEPLOY_PUBLIC_KEY)\n",
              pub.c_str(), sign::hex(pk).c_str(), sign::hex(imbrt::signature::key_id_of(pk)).c_str());
  return cli::kExitSuccess;
}

int run_sign(const SignOptions& o) {
  const std::string key_path = o.key.empty() ? sign::default_secret_key().string() : o.key;
  const sign::SecretKey key = sign::read_secret_key(key_path);
  const std::vector<std::uint8_t> blob = read_file(o.in);
  check_output_target(o.out);
  const std::vector<std::uint8_t> image =
      cli::naming_file(o.in, [&] { return sign::sign_blob(blob, key, o.security_version); });
  write_file(o.out, image);
  std::printf("wrote %s: %s signed, security version %u, key id %s, %zu + %zu bytes\n", o.out.c_str(),
              o.in.c_str(), o.security_version, sign::hex(imbrt::signature::key_id_of(key.public_key())).c_str(),
              blob.size(), imbrt::signature::kManifestBytes);
  return cli::kExitSuccess;
}

int run_verify(const VerifyOptions& o) {
  using namespace imbrt::signature;
  const std::string key_path = o.key.empty() ? sign::default_public_key().string() : o.key;
  const PublicKey key = sign::read_public_key(key_path);
  const std::vector<std::uint8_t> bytes = read_input_bytes(o.image, input_kind::kImage);
  const std::span<const std::byte> image(reinterpret_cast<const std::byte*>(bytes.data()), bytes.size());
  const ImageCheck c = check_image(image, TrustPolicy{&key, false, o.min_version});
  if (c.verdict != Verdict::ok) {
    cli::print_error("blob verify", o.image + ": refused: " + to_string(c.verdict) + " (key " + key_path + ")");
    return cli::kExitFailure;
  }
  const Manifest m = read_manifest(split_image(image).manifest);
  std::printf("%s: signature ok (key %s, key id %s), security version %u, runtime ABI %u, blob %u bytes\n",
              o.image.c_str(), key_path.c_str(), sign::hex(m.key_id).c_str(), m.security_version, m.runtime_abi,
              m.blob_length);
  return cli::kExitSuccess;
}

}  // namespace

void register_sign_commands(CLI::App& app, int& exit_code) {
  auto* key = app.add_subcommand("key", "Deploy keys (Ed25519) for signed blobs");
  key->require_subcommand(1);
  auto key_new = std::make_shared<KeyNewOptions>();
  auto* kn = key->add_subcommand("new", "Write a new key pair: a private key file (0600) and a public key file");
  kn->add_option("PRIVATE", key_new->secret,
                 "Private key file to create (default: $IMB_KEY_DIR or ~/.config/imbrt, deploy.key)");
  kn->add_option("--public", key_new->public_key, "Public key file (default: PRIVATE.pub; deploy.pub for the default key)");
  cli::report_into(*kn, "key new", exit_code, [key_new] { return run_key_new(*key_new); });

  CLI::App* blob = app.get_subcommand("blob");  // registered by tools/blob
  auto sign = std::make_shared<SignOptions>();
  auto* sg = blob->add_subcommand("sign", "Append a signed manifest (hash, plant, security version, ABI) to a blob");
  sg->add_option("IN", sign->in, "Blob file")->required();
  sg->add_option("OUT", sign->out, "Signed blob to write")->required();
  sg->add_option("--key", sign->key, "Private key file (default: the default key folder's deploy.key)");
  cli::add_number_option(*sg, "--security-version", sign->security_version,
                         "Anti-rollback counter: the device refuses versions below the highest it accepted")
      ->required();
  cli::report_into(*sg, "blob sign", exit_code, [sign] { return run_sign(*sign); });

  auto verify = std::make_shared<VerifyOptions>();
  auto* vf = blob->add_subcommand("verify", "Check a signed blob's manifest and signature (exit 1 if refused)");
  vf->add_option("IMAGE", verify->image, "Signed blob")->required();
  vf->add_option("--key", verify->key, "Public key file (default: the default key folder's deploy.pub)");
  cli::add_number_option(*vf, "--min-version", verify->min_version, "Refuse security versions below this")
      ->capture_default_str();
  cli::report_into(*vf, "blob verify", exit_code, [verify] { return run_verify(*verify); });
}

}  // namespace imb
