// Fixed16 outputs must be bit-identical on every architecture: the example
// blob's actor and VE on the golden inputs (golden_inputs.hpp) against the
// committed tests/data/golden_fixed16.csv. The same file is compiled into
// targets/mps2/fw_golden.cpp for the Cortex-M4F and M3; this test runs on
// x86-64 and, through qemu-aarch64, on aarch64.
// Regenerate (only when the fixed-point semantics change on purpose):
//   IMBRT_WRITE_GOLDEN=tests/data/golden_fixed16.csv build/host/bin/test_golden_vectors
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "core/blob/blob_reader.hpp"
#include "core/blob/load_network.hpp"
#include "core/models/cartpole.hpp"
#include "tests/embedded/golden_inputs.hpp"

namespace imbrt {
namespace {

std::vector<std::byte> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<char> chars((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::byte> out(chars.size());
  for (std::size_t i = 0; i < chars.size(); ++i) out[i] = static_cast<std::byte>(chars[i]);
  return out;
}

template <class Net>
std::string line(const char* name, const Net& net, int v) {
  const auto x = golden::inputs<Net::kIn>(v);
  std::array<std::int32_t, Net::kOut> y{};
  net.forward_q16(x, y);
  std::ostringstream s;
  s << name << "," << v;
  for (auto q : y) s << "," << q;
  return s.str();
}

TEST(GoldenVectors, Fixed16OutputsEqualTheCommittedFile) {
  const auto blob = read_bytes(std::string(IMBRT_TEST_DATA_DIR) + "/example_actor_fixed.imb");
  BlobView view;
  ASSERT_EQ(parse_blob(blob, view), Status::ok);
  static CartpoleActor<Fixed16> actor;
  static CartpoleVe<Fixed16> ve;
  ASSERT_EQ(load_networks(view, LoadTarget{Role::actor, actor}, LoadTarget{Role::ve, ve}), Status::ok);

  std::vector<std::string> computed;
  for (int v = 0; v < golden::kVectors; ++v) computed.push_back(line("actor", actor, v));
  for (int v = 0; v < golden::kVectors; ++v) computed.push_back(line("ve", ve, v));

  if (const char* out = std::getenv("IMBRT_WRITE_GOLDEN")) {
    const std::string tmp = std::string(out) + ".tmp";
    {
      std::ofstream f(tmp);
      f << "# network,vector,outputs (Q16.16) of tests/data/example_actor_fixed.imb on golden_inputs.hpp\n";
      for (const auto& l : computed) f << l << "\n";
      ASSERT_TRUE(f.good()) << "cannot write " << tmp;
    }
    ASSERT_EQ(std::rename(tmp.c_str(), out), 0) << "cannot rename " << tmp << " to " << out;
  }

  std::ifstream f(std::string(IMBRT_TEST_DATA_DIR) + "/golden_fixed16.csv");
  ASSERT_TRUE(f.good()) << "tests/data/golden_fixed16.csv missing";
  std::vector<std::string> expected;
  for (std::string l; std::getline(f, l);)
    if (!l.empty() && l[0] != '#') expected.push_back(l);
  ASSERT_EQ(expected.size(), computed.size());
  for (std::size_t i = 0; i < computed.size(); ++i) EXPECT_EQ(computed[i], expected[i]) << "line " << i + 2;
}

}  // namespace
}  // namespace imbrt
