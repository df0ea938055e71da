#pragma once
// The deploy tests' fixture: the host end (targets/hil/deploy_host.hpp)
// inside a lockstep episode against the device end (targets/mps2/
// link_device.hpp + deploy_receiver.hpp) on three RAM-backed slots, in one
// process over byte queues; and the host's frames built by hand (Manual).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <memory>
#include <tuple>
#include <vector>

#include "targets/hil/deploy_host.hpp"
#include "sim/cartpole.hpp"
#include "targets/hil/hil_episode.hpp"
#include "targets/mps2/blob_slots.hpp"
#include "core/plants/cartpole/runtime.hpp"
#include "targets/mps2/plant_blob_target.hpp"
#include "targets/mps2/deploy_receiver.hpp"
#include "targets/mps2/link_device.hpp"
#include "tests/hil/hil_test_util.hpp"
#include "tests/hil/deploy_test_util.hpp"

namespace deploy_fixture {

using imbrt::link::NackReason;
using hil_test::Queue;
using Step = imbrt::CartpoleControlStep<float, imbrt::DenseViewT>;  // the firmware's: weights read in place
using Target = imbrt::deploy::PlantBlobTarget<imbrt::cartpole::Profile, float>;
using Networks = Target::Networks;
using Receiver = imbrt::deploy::DeployReceiver<Target>;

using hil_test::QueueLink;
using Device = imbrt::link::LinkDevice<imbrt::cartpole::Profile, QueueLink, Step, Receiver>;

// The host's link: waiting runs the device on what the host sent; a power
// cut after `cut_after_bytes` device-read bytes stops the device for good.
struct HostLink {
  Queue& in;
  Queue& out;
  Device* device = nullptr;
  long cut_after_bytes = -1;
  bool read(std::byte& b) { return QueueLink{in, out}.read(b); }
  bool write(std::span<const std::byte> bytes) { return QueueLink{in, out}.write(bytes); }
  bool wait_readable(int) {
    while (in.empty() && !out.empty()) {
      if (cut_after_bytes == 0) return false;  // the device is off
      if (cut_after_bytes > 0) --cut_after_bytes;
      device->poll();
    }
    return !in.empty();
  }
};

using namespace deploy_test;

class Deploy : public ::testing::Test {
 protected:
  void SetUp() override {
    builtin = read_bytes(hil_test::kTrainedBlob);
    ASSERT_FALSE(builtin.empty()) << hil_test::kTrainedBlob;
    // The new blob: the trained one with a different actor (its output bias moved).
    good = with_actor_bias_moved(builtin, 0.05f);
    region.assign(3 * 48 * 1024, std::byte{0xFF});  // never-written memory: no valid header
    boot();
  }

  // Power-on: the boot selection over the slots, then a fresh device.
  void boot() {
    to_device.clear();
    to_host.clear();
    nets = std::make_unique<Networks>();
    slots = std::make_unique<imbrt::deploy::BlobSlots>(region);
    target = std::make_unique<Target>(*nets, builtin);
    ASSERT_EQ(imbrt::load_cartpole_networks<float>(builtin, *nets), imbrt::Status::ok);
    boot_slot = imbrt::deploy::select_boot_slot(*slots, [&](std::span<const std::byte> b) {
      return target->check(b) == NackReason::none;
    });
    if (boot_slot >= 0) target->activate(slots->slot(boot_slot));
    cfg = hil_test::firmware_config(nets->metadata);
    step = std::make_unique<Step>(nets->actor, nets->ve, nets->fallback, cfg);
    receiver = std::make_unique<Receiver>(*slots, *target, boot_slot);
    device = std::make_unique<Device>(
        device_end, *step,
        imbrt::link::device_hello<decltype(Networks::actor), decltype(Networks::ve), decltype(Networks::fallback)>(
            0, nets->metadata, 1),
        *receiver);
    device->announce();
    host_end.device = device.get();
    host_end.cut_after_bytes = -1;
  }

  // An episode of `steps` periods with `deploy(tx, rx)` before period `at`.
  template <class Fn>
  imb::hil::HilResult episode(int steps, int at, Fn deploy, std::uint32_t nonce = 0x1D5EEDu) {
    imb::hil::HilOptions o;
    o.steps = steps;
    o.seed = 11;
    o.session_nonce = nonce;
    o.between_periods = [&](int k, imbrt::link::LinkSender& tx, imbrt::link::LinkReceiver& rx) -> std::string {
      if (k != at) return {};
      imb::hil::DeploySender<HostLink> sender(host_end, tx, rx);
      deploy(sender);
      return {};
    };
    return imb::hil::run_hil_episode<imbrt::cartpole::Profile, imb::plant::CartPole>(host_end, o);
  }

  // The refused deploy leaves the episode identical to one without a deploy.
  void expect_unchanged_by(const imb::hil::HilResult& r) {
    ASSERT_TRUE(r.error.empty()) << r.error;
    EXPECT_EQ(r.commands_missing, 0);
    EXPECT_EQ(r.device.steps, static_cast<std::uint32_t>(r.steps));
    boot();
    const imb::hil::HilResult plain = episode(r.steps, -1, [](auto&) {});
    ASSERT_EQ(plain.commands.size(), r.commands.size());
    for (std::size_t k = 0; k < r.commands.size(); ++k) ASSERT_EQ(plain.commands[k], r.commands[k]) << k;
    EXPECT_EQ(receiver->switches(), 0u);
  }

  // Every layer of the running networks reads its weights from `blob`.
  bool bound_to(std::span<const std::byte> blob) const {
    auto in = [&](const void* p) {
      const auto* b = static_cast<const std::byte*>(p);
      return !blob.empty() && b >= blob.data() && b < blob.data() + blob.size();
    };
    bool all = true;
    auto layers_in = [&](const auto& model) {
      std::apply([&](const auto&... l) { ((all = all && in(l.weight) && in(l.bias)), ...); }, model.layers);
    };
    layers_in(nets->actor);
    layers_in(nets->ve);
    layers_in(nets->fallback);
    return all;
  }

  Bytes builtin, good, region;
  Queue to_device, to_host;
  QueueLink device_end{to_device, to_host};
  HostLink host_end{to_host, to_device};
  std::unique_ptr<Networks> nets;
  std::unique_ptr<imbrt::deploy::BlobSlots> slots;
  std::unique_ptr<Target> target;
  int boot_slot = -1;
  imbrt::cartpole::ControlConfig cfg;
  std::unique_ptr<Step> step;
  std::unique_ptr<Receiver> receiver;
  std::unique_ptr<Device> device;
};

// The host's frames built by hand: a chunk with a wrong CRC, a transfer cut
// short, a whole-blob CRC that does not match, a session that ends mid-transfer.
struct Manual {
  template <class S>
  static imb::hil::DeployAnswer begin(S& s, const Bytes& b, std::uint32_t crc, imb::hil::DeployOutcome& o) {
    imbrt::link::BlobBeginMsg m;
    m.total_length = static_cast<std::uint32_t>(b.size());
    m.blob_crc = crc;
    return s.exchange_raw(m, o);
  }
  template <class S>
  static imb::hil::DeployAnswer chunk(S& s, const Bytes& b, std::size_t at, imb::hil::DeployOutcome& o, std::uint32_t flip = 0) {
    imbrt::link::BlobChunkMsg c;
    c.offset = static_cast<std::uint32_t>(at);
    c.data = std::span<const std::byte>(b).subspan(at, std::min<std::size_t>(256, b.size() - at));
    c.chunk_crc = imbrt::crc32(c.data) ^ flip;
    return s.exchange_raw(c, o);
  }
  template <class S>
  static imb::hil::DeployAnswer commit(S& s, const Bytes& b, std::uint32_t crc, imb::hil::DeployOutcome& o) {
    imbrt::link::BlobCommitMsg m;
    m.total_length = static_cast<std::uint32_t>(b.size());
    m.blob_crc = crc;
    return s.exchange_raw(m, o);
  }
};

}  // namespace deploy_fixture
