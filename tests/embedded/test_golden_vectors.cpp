// Fixed16 outputs must be bit-identical on every architecture, float outputs
// within kFloatTolerance (summation order and FMA contraction differ between
// kernels and compilers; test_nn_forward bounds float against double at 1e-5
// relative too). Each plant's golden blob's actor and VE on the golden inputs
// (golden_inputs.hpp) against its committed CSV (tests/data/golden_fixed16.cmake:
// the cart-pole's example blob and golden_fixed16.csv, the pendulum's trained
// blob in Fixed16). The firmware plant's file is compiled into
// targets/mps2/fw_golden.cpp for the Cortex-M4F and M3; this test runs on
// x86-64 and, through qemu-aarch64, on aarch64.
// Regenerate (only when the semantics change on purpose):
//   IMBRT_WRITE_GOLDEN=tests/data build/host/bin/test_golden_vectors
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "core/blob/blob_reader.hpp"
#include "core/blob/load_network.hpp"
#include "core/plants/cartpole/profile.hpp"
#include "core/plants/pendulum/profile.hpp"
#include "targets/mps2/golden_inputs.hpp"

namespace imbrt {
namespace {
using namespace cartpole;  // the plant these vectors are for

std::vector<std::byte> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<char> chars((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::byte> out(chars.size());
  for (std::size_t i = 0; i < chars.size(); ++i) out[i] = static_cast<std::byte>(chars[i]);
  return out;
}

constexpr double kFloatTolerance = 1e-5;  // absolute, plus the same relative to the value

void write_atomically(const std::string& path, const std::string& header, const std::vector<std::string>& lines) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    f << header << "\n";
    for (const auto& l : lines) f << l << "\n";
    ASSERT_TRUE(f.good()) << "cannot write " << tmp;
  }
  ASSERT_EQ(std::rename(tmp.c_str(), path.c_str()), 0) << "cannot rename " << tmp << " to " << path;
}

std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream f(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(f, l);)
    if (!l.empty() && l[0] != '#') out.push_back(l);
  return out;
}

template <class Net>
std::string float_line(const char* name, const Net& net, int v) {
  std::array<float, Net::kIn> x{};
  const auto q = golden::inputs<Net::kIn>(v);
  for (int j = 0; j < Net::kIn; ++j) x[j] = fx::q16_to_float(q[j]);
  std::array<float, Net::kOut> y{};
  net.forward(x, y);
  std::ostringstream s;
  s.precision(9);
  s << name << "," << v;
  for (float f : y) s << "," << f;
  return s.str();
}

std::vector<double> numbers(const std::string& l) {
  std::vector<double> out;
  std::istringstream s(l.substr(l.find(',') + 1));
  for (std::string cell; std::getline(s, cell, ',');) out.push_back(std::stod(cell));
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

// Plant P's golden set (tests/data/golden_fixed16.cmake: its blob and CSV):
// P's compiled actor and VE in Fixed16 give exactly the committed outputs.
template <class P>
void expect_fixed16_equals_committed(const std::string& blob_name, const std::string& csv_name) {
  const std::string data = IMBRT_TEST_DATA_DIR;
  const auto blob = read_bytes(data + "/" + blob_name);
  BlobView view;
  ASSERT_EQ(parse_blob(blob, view), Status::ok) << blob_name;
  static typename P::template Actor<Fixed16> actor;
  static typename P::template Ve<Fixed16> ve;
  ASSERT_EQ(load_networks(view, LoadTarget{Role::actor, actor}, LoadTarget{Role::ve, ve}), Status::ok) << blob_name;

  std::vector<std::string> computed;
  for (int v = 0; v < golden::kVectors; ++v) computed.push_back(line("actor", actor, v));
  for (int v = 0; v < golden::kVectors; ++v) computed.push_back(line("ve", ve, v));

  const char* dir = std::getenv("IMBRT_WRITE_GOLDEN");
  if (dir) {
    write_atomically(std::string(dir) + "/" + csv_name,
                     "# network,vector,outputs (Q16.16) of tests/data/" + blob_name + " on targets/mps2/golden_inputs.hpp",
                     computed);
  }
  const auto expected = read_lines(data + "/" + csv_name);
  ASSERT_EQ(expected.size(), computed.size()) << "tests/data/" << csv_name << " missing or stale";
  for (std::size_t i = 0; i < computed.size(); ++i) EXPECT_EQ(computed[i], expected[i]) << csv_name << " line " << i + 2;
}

TEST(GoldenVectors, Fixed16OutputsEqualTheCommittedFile) {
  expect_fixed16_equals_committed<cartpole::Profile>(IMBRT_GOLDEN_BLOB_cartpole, IMBRT_GOLDEN_CSV_cartpole);
}

// The pendulum's trained blob in Fixed16, the weights its firmware runs
// (fw_golden with -DIMBRT_FIRMWARE_PLANT=pendulum checks the same file).
TEST(GoldenVectors, PendulumFixed16OutputsEqualTheCommittedFile) {
  expect_fixed16_equals_committed<pendulum::Profile>(IMBRT_GOLDEN_BLOB_pendulum, IMBRT_GOLDEN_CSV_pendulum);
}

TEST(GoldenVectors, FloatOutputsWithinToleranceOfTheCommittedFile) {
  const auto blob = read_bytes(std::string(IMBRT_TEST_DATA_DIR) + "/example_actor_float.imb");
  BlobView view;
  ASSERT_EQ(parse_blob(blob, view), Status::ok);
  static CartpoleActor<float> actor;
  static CartpoleVe<float> ve;
  ASSERT_EQ(load_networks(view, LoadTarget{Role::actor, actor}, LoadTarget{Role::ve, ve}), Status::ok);
  std::vector<std::string> computed;
  for (int v = 0; v < golden::kVectors; ++v) computed.push_back(float_line("actor", actor, v));
  for (int v = 0; v < golden::kVectors; ++v) computed.push_back(float_line("ve", ve, v));
  if (const char* dir = std::getenv("IMBRT_WRITE_GOLDEN")) {
    write_atomically(std::string(dir) + "/golden_float.csv",
                     "# network,vector,outputs of tests/data/example_actor_float.imb on the golden inputs as floats",
                     computed);
  }
  const auto expected = read_lines(std::string(IMBRT_TEST_DATA_DIR) + "/golden_float.csv");
  ASSERT_EQ(expected.size(), computed.size()) << "tests/data/golden_float.csv missing or stale";
  for (std::size_t i = 0; i < computed.size(); ++i) {
    const auto got = numbers(computed[i]);
    const auto want = numbers(expected[i]);
    ASSERT_EQ(got.size(), want.size()) << "line " << i + 2;
    for (std::size_t k = 0; k < got.size(); ++k)
      EXPECT_NEAR(got[k], want[k], kFloatTolerance * (1.0 + std::abs(want[k]))) << "line " << i + 2;
  }
}

}  // namespace
}  // namespace imbrt
