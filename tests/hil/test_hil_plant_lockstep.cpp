// The second plant's firmware in lockstep with the host (issue 21): a
// fault-free Pendulum-v1 episode with fw_link_loop built for the pendulum
// (IMBRT_FIRMWARE_PLANT=pendulum) under QEMU, and the same episode in process
// on the networks the firmware runs. Fixed16 (the M3) must give the host's
// commands bit for bit over the whole episode; float (the M4F) within 1e-4
// (libm and FMA contraction differ in the last bits). IMBRT_HIL_FIRMWARE,
// IMBRT_HIL_MACHINE and IMBRT_HIL_BLOB (the blob the firmware embeds) are set
// by tests/hil/CMakeLists.txt.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <fstream>
#include <iostream>
#include <iterator>
#include <vector>

#include "core/control/strategy.hpp"
#include "core/nn/fixed16.hpp"
#include "core/plants/pendulum/profile.hpp"
#include "core/plants/plant_runtime.hpp"
#include "sim/pendulum.hpp"
#include "targets/fault_host/episode_runner.hpp"
#include "targets/hil/hil_episode.hpp"
#include "targets/hil/qemu_link.hpp"
#include "tests/hil/qemu_test_util.hpp"

namespace {

using Profile = imbrt::pendulum::Profile;
using hil_test::env;

std::vector<std::byte> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<char> c((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::byte> out(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) out[i] = static_cast<std::byte>(c[i]);
  return out;
}

// The in-process episode on the networks of scalar S, configured as fw_link_loop configures them.
template <class S>
std::vector<imb::fault::TracePoint> in_process(const std::vector<std::byte>& blob, int steps, std::uint64_t seed) {
  static imbrt::PlantNetworks<Profile, S> nets;
  EXPECT_EQ(imbrt::load_plant_networks(std::span<const std::byte>(blob), nets), imbrt::Status::ok);
  const auto cfg = imbrt::apply_strategy(imbrt::configure_from_blob(imbrt::ControlConfigT<Profile>{}, nets.metadata),
                                         imbrt::Strategy::ve_bridging);
  imb::fault::EpisodeOptions eo;
  eo.seed = seed;
  eo.steps = steps;
  std::vector<imb::fault::TracePoint> trace;
  const imb::fault::EpisodeResult r = imb::fault::run_episode<imb::plant::Pendulum>(nets, cfg, {}, eo, &trace);
  EXPECT_TRUE(r.survived) << "in process: fell at step " << r.steps;
  return trace;
}

TEST(HilPlantLockstep, PendulumCommandsAreTheHostsFixed16BitForBitFloatWithin1e4) {
  ASSERT_FALSE(env("IMBRT_HIL_FIRMWARE").empty() || env("IMBRT_HIL_MACHINE").empty() || env("IMBRT_HIL_BLOB").empty())
      << "set IMBRT_HIL_FIRMWARE, IMBRT_HIL_MACHINE and IMBRT_HIL_BLOB";
  const bool fixed = env("IMBRT_HIL_MACHINE") == "mps2-an385";
  const std::vector<std::byte> blob = read_bytes(env("IMBRT_HIL_BLOB"));
  ASSERT_FALSE(blob.empty()) << env("IMBRT_HIL_BLOB");
  constexpr int kSteps = 300;
  constexpr std::uint64_t kSeed = 11;

  imb::hil::QemuLink link(hil_test::qemu_options());
  imb::hil::HilOptions o;
  o.steps = kSteps;
  o.seed = kSeed;
  std::vector<imb::fault::TracePoint> device;
  o.trace = &device;
  const imb::hil::HilResult r = imb::hil::run_hil_episode<Profile, imb::plant::Pendulum>(link, o);
  ASSERT_TRUE(r.error.empty()) << r.error << " (QEMU status " << link.exit_status() << ")";
  EXPECT_TRUE(r.survived) << "fell at step " << r.steps;
  EXPECT_EQ(imb::hil::hello_plant_id(r.device_hello), "pendulum");
  EXPECT_EQ(r.device_hello.number_type, fixed ? 1 : 0);

  const auto host = fixed ? in_process<imbrt::Fixed16>(blob, kSteps, kSeed) : in_process<float>(blob, kSteps, kSeed);
  ASSERT_EQ(device.size(), static_cast<std::size_t>(kSteps));
  ASSERT_EQ(host.size(), device.size());
  int differing = 0;
  double worst = 0;
  for (std::size_t k = 0; k < host.size(); ++k) {
    const float a = device[k].command, b = host[k].command;
    worst = std::max(worst, static_cast<double>(std::fabs(a - b)));
    if (std::bit_cast<std::uint32_t>(a) != std::bit_cast<std::uint32_t>(b)) ++differing;
  }
  std::cout << env("IMBRT_HIL_MACHINE") << ": " << differing << " of " << host.size()
            << " commands differ from the host's in some bit, worst |difference| " << worst << "\n";
  if (fixed)
    EXPECT_EQ(differing, 0) << "Fixed16 on the M3 must be the host's bit for bit";
  else
    EXPECT_LE(worst, 1e-4);
}

}  // namespace
