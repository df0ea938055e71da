#pragma once
// The trained blob's networks and the firmware's control configuration, for
// host-side host-in-the-loop tests.
#include <deque>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <span>
#include <vector>

#include "core/plants/cartpole/runtime.hpp"
#include "core/control/strategy.hpp"

namespace hil_test {

inline const char* kTrainedBlob = IMBRT_TEST_DATA_DIR "/trained_cartpole.imb";

inline std::unique_ptr<imbrt::CartpoleNetworks<float>> load_trained() {
  std::ifstream in(kTrainedBlob, std::ios::binary);
  if (!in) return nullptr;
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto nets = std::make_unique<imbrt::CartpoleNetworks<float>>();
  if (imbrt::load_cartpole_networks<float>(std::as_bytes(std::span<const char>(bytes.data(), bytes.size())), *nets) !=
      imbrt::Status::ok)
    return nullptr;
  return nets;
}

// As fw_link_loop.cpp configures it.
inline imbrt::cartpole::ControlConfig firmware_config(const imbrt::BlobMetadata& m) {
  return imbrt::apply_strategy(imbrt::configure_from_blob(imbrt::cartpole::ControlConfig{}, m), imbrt::Strategy::ve_bridging);
}

// One end of an in-process byte link: reads what the other end wrote.
using Queue = std::deque<std::byte>;
struct QueueLink {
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

}  // namespace hil_test
