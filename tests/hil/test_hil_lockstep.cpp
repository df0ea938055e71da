// The host end (targets/hil/hil_episode.hpp) against the device end
// (targets/mps2/link_device.hpp) in one process, over byte queues: the
// lockstep protocol without QEMU. On a clean link the episode is the
// in-process campaign's nominal episode, step for step.
#include <gtest/gtest.h>

#include <deque>
#include <functional>

#include "core/link/messages.hpp"
#include "targets/fault_host/episode.hpp"
#include "targets/hil/hil_episode.hpp"
#include "targets/mps2/link_device.hpp"
#include "tests/hil/hil_test_util.hpp"

namespace {

using Queue = std::deque<std::byte>;
using Step = imbrt::CartpoleControlStep<float>;

struct DeviceEnd {
  Queue& in;
  Queue& out;
  bool read(std::byte& b) {
    if (in.empty()) return false;
    b = in.front();
    in.pop_front();
    return true;
  }
  bool write(std::span<const std::byte> bytes) {
    out.insert(out.end(), bytes.begin(), bytes.end());
    return true;
  }
};

// The host's link: waiting for bytes runs the device on what the host sent.
struct HostEnd {
  Queue& in;
  Queue& out;
  imbrt::link::LinkDevice<DeviceEnd, Step>* device = nullptr;
  std::size_t reboot_after_bytes = 0;  // > 0: the device restarts once, after this many bytes
  std::function<void()> reboot{};
  std::size_t served = 0;

  bool read(std::byte& b) { return DeviceEnd{in, out}.read(b); }
  bool write(std::span<const std::byte> bytes) { return DeviceEnd{in, out}.write(bytes); }
  bool wait_readable(int) {
    while (in.empty() && !out.empty()) {
      device->poll();
      if (reboot_after_bytes != 0 && ++served == reboot_after_bytes) reboot();
    }
    return !in.empty();
  }
};

class Lockstep : public ::testing::Test {
 protected:
  void SetUp() override {
    nets = hil_test::load_trained();
    ASSERT_NE(nets, nullptr) << hil_test::kTrainedBlob;
    cfg = hil_test::firmware_config(nets->metadata);
    step = std::make_unique<Step>(nets->actor, nets->ve, nets->fallback, cfg);
    boot();
  }
  void boot() {
    device = std::make_unique<imbrt::link::LinkDevice<DeviceEnd, Step>>(
        device_end, *step,
        imbrt::link::device_hello<imbrt::CartpoleActor<float>, imbrt::CartpoleVe<float>, imbrt::CartpoleFallback<float>>(
            0, nets->metadata, 1));
    device->announce();
    host_end.device = device.get();
  }

  Queue to_device, to_host;
  DeviceEnd device_end{to_device, to_host};
  HostEnd host_end{to_host, to_device, nullptr, 0, {}, 0};
  std::unique_ptr<imbrt::CartpoleNetworks<float>> nets;
  imbrt::ControlConfig cfg;
  std::unique_ptr<Step> step;
  std::unique_ptr<imbrt::link::LinkDevice<DeviceEnd, Step>> device;
};

TEST_F(Lockstep, CleanLinkEpisodeEqualsTheInProcessOne) {
  imb::hil::HilOptions o;
  o.steps = 300;
  o.seed = 11;
  const imb::hil::HilResult r = imb::hil::run_hil_episode(host_end, o);
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_TRUE(r.announced);
  EXPECT_TRUE(r.survived) << "fell at step " << r.steps;
  EXPECT_EQ(r.commands_applied, 300);
  EXPECT_EQ(r.commands_missing, 0);
  EXPECT_EQ(r.host.dropped_total(), 0u);
  EXPECT_EQ(r.device.steps, 300u);
  for (std::uint32_t d : r.device.frames_dropped) EXPECT_EQ(d, 0u);
  EXPECT_EQ(r.device_hello.networks[0], imbrt::link::shape_of<imbrt::CartpoleActor<float>>(1));
  EXPECT_STREQ(r.device_hello.plant_id.data(), "cartpole");

  imb::fault::EpisodeOptions eo;
  eo.seed = 11;
  eo.steps = 300;
  const imb::fault::EpisodeResult in_process = imb::fault::run_episode(*nets, cfg, imb::fault::Scenario{}, eo);
  EXPECT_EQ(in_process.steps, r.steps);
  EXPECT_EQ(in_process.worst_theta, r.worst_theta);  // bit for bit: same samples, ticks and commands
  EXPECT_EQ(in_process.worst_x, r.worst_x);
}

TEST_F(Lockstep, DeviceRestartMidEpisodeIsReported) {
  host_end.reboot_after_bytes = 4000;
  host_end.reboot = [&] {
    to_device.clear();
    boot();
  };
  imb::hil::HilOptions o;
  o.steps = 300;
  const imb::hil::HilResult r = imb::hil::run_hil_episode(host_end, o);
  EXPECT_EQ(r.error, "the device restarted mid-episode");
  EXPECT_TRUE(r.announced);
  EXPECT_LT(r.steps, 300);
}

}  // namespace
