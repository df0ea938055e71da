// libFuzzer target: the fault scenario and scenario-set parsers
// (targets/fault_host/scenario.cpp). Any file either loads or is refused with
// an exception derived from std::exception; crashes, leaks and UB are bugs.
#include <exception>

#include "core/plants/cartpole/profile.hpp"
#include "targets/fault_host/scenario.hpp"
#include "tests/fuzz/fuzz_temp_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = fuzz::scratch_path("scenario", ".toml");
  fuzz::write_scratch(path, data, size);
  fuzz::on_small_stack([&] {  // deep nesting overflows at a few hundred bytes (fuzz_temp_file.hpp)
    try {
      (void)imb::fault::load_scenario(path, imb::fault::channel_names_of<imbrt::cartpole::Profile>());
    } catch (const std::exception&) {
    }
    try {
      (void)imb::fault::load_scenario_set(path);
    } catch (const std::exception&) {
    }
  });
  return 0;
}
