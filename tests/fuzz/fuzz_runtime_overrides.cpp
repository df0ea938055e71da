// libFuzzer target: `imb campaign --runtime` override files
// (tools/campaign/runtime_overrides.cpp). Any file either yields a
// ControlConfig or is refused with a std::exception.
#include <exception>

#include "tests/fuzz/fuzz_temp_file.hpp"
#include "tools/campaign/runtime_overrides.hpp"
#include "core/plants/cartpole/runtime.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = fuzz::scratch_path("overrides", ".toml");
  fuzz::write_scratch(path, data, size);
  fuzz::on_small_stack([&] {  // deep nesting overflows at a few hundred bytes (fuzz_temp_file.hpp)
    try {
      (void)imb::campaign::load_runtime_overrides<imbrt::cartpole::Profile>(path, imbrt::cartpole::ControlConfig{});
    } catch (const std::exception&) {
    }
  });
  return 0;
}
