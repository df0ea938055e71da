// imb key new, imb blob sign, imb blob verify as a user runs them (docs/cli.md,
// docs/security.md): the private key file is 0600 whatever the umask and is
// never replaced; a signed blob verifies with its key and is refused, exit 1
// naming the file and the reason, with another key, cut short, below a
// minimum version or altered; a file that is no key is refused naming its line.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/cli/imb_process.hpp"

namespace {
namespace fs = std::filesystem;
using imb_test::fresh_dir;
using imb_test::imb;
using imb_test::slurp;

const std::string kBlob = std::string(IMB_TEST_DATA_DIR) + "/example_actor_float.imb";

mode_t mode_of(const fs::path& p) {
  struct stat st {};
  EXPECT_EQ(::stat(p.c_str(), &st), 0) << p;
  return st.st_mode & 0777;
}

TEST(SignCli, TheNewPrivateKeyIsOwnerOnlyAndNeverReplaced) {
  const fs::path dir = fresh_dir("sign/key");
  const mode_t old = ::umask(0);  // the most permissive umask: the file must still be 0600
  const auto r = imb({"key", "new", (dir / "k.key").string()}, dir);
  ::umask(old);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(mode_of(dir / "k.key"), 0600u);
  EXPECT_TRUE(fs::exists(dir / "k.key.pub"));
  const std::string before = slurp(dir / "k.key");
  const auto again = imb({"key", "new", (dir / "k.key").string()}, dir);
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.err.find("k.key"), std::string::npos) << again.err;
  EXPECT_EQ(slurp(dir / "k.key"), before);
  EXPECT_EQ(r.out.find(before.substr(before.find('\n') + 1, 16)), std::string::npos) << "the secret was printed";
}

TEST(SignCli, ASignedBlobVerifiesOnlyWithItsKeyWhole) {
  const fs::path dir = fresh_dir("sign/verify");
  ASSERT_EQ(imb({"key", "new", (dir / "a.key").string()}, dir).exit_code, 0);
  ASSERT_EQ(imb({"key", "new", (dir / "b.key").string()}, dir).exit_code, 0);
  const std::string signed_blob = (dir / "s.imb").string();
  const auto s = imb({"blob", "sign", kBlob, signed_blob, "--key", (dir / "a.key").string(), "--security-version", "4"}, dir);
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_EQ(imb({"blob", "verify", signed_blob, "--key", (dir / "a.key.pub").string()}, dir).exit_code, 0);
  const auto refused = [&](const std::vector<std::string>& args, const std::string& reason) {
    const auto r = imb(args, dir);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find(reason), std::string::npos) << r.err;
  };
  refused({"blob", "verify", signed_blob, "--key", (dir / "b.key.pub").string()}, "signed with another key");
  refused({"blob", "verify", signed_blob, "--key", (dir / "a.key.pub").string(), "--min-version", "5"},
          "security version below the minimum");
  refused({"blob", "verify", kBlob, "--key", (dir / "a.key.pub").string()}, "unsigned blob refused");
  std::string bytes = slurp(signed_blob);
  std::ofstream(dir / "cut.imb", std::ios::binary) << bytes.substr(0, bytes.size() - 1);
  refused({"blob", "verify", (dir / "cut.imb").string(), "--key", (dir / "a.key.pub").string()}, "truncated");
  bytes[200] = static_cast<char>(bytes[200] ^ 1);
  std::ofstream(dir / "forged.imb", std::ios::binary) << bytes;
  refused({"blob", "verify", (dir / "forged.imb").string(), "--key", (dir / "a.key.pub").string()}, "bad signature");
  refused({"blob", "sign", signed_blob, (dir / "twice.imb").string(), "--key", (dir / "a.key").string(),
           "--security-version", "1"},
          "already signed");
  EXPECT_FALSE(fs::exists(dir / "twice.imb"));
  std::ofstream(dir / "junk.pub") << "imbrt ed25519 public key\nxyz\n";
  refused({"blob", "verify", signed_blob, "--key", (dir / "junk.pub").string()}, "junk.pub:2:");
}

}  // namespace
