// libFuzzer target: the trainer's configuration (tools/train/train_config.cpp):
// the whole input as a TOML config file, and its first line as one
// `--set key=value`. Refusals are std::exceptions; nothing else may happen.
// The file is parsed on a small stack (fuzz::on_small_stack) so that nesting
// a parser recurses on shows as a crash at a size the fuzzer reaches; seeds
// and tests/fuzz/toml.dict (scripts/fuzz.sh) give it '[', '.' and '{'.
#include <exception>
#include <string>

#include "tests/fuzz/fuzz_temp_file.hpp"
#include "tools/train/train_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = fuzz::scratch_path("train", ".toml");
  fuzz::write_scratch(path, data, size);
  fuzz::on_small_stack([&] {
    try {
      imb::train::TrainConfig c;
      imb::train::load_config_file(c, path);
    } catch (const std::exception&) {
    }
  });
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string line = text.substr(0, text.find('\n'));
  const auto eq = line.find('=');
  if (eq == std::string::npos) return 0;
  try {
    imb::train::TrainConfig c;
    imb::train::set_config_value(c, line.substr(0, eq), line.substr(eq + 1));
  } catch (const std::exception&) {
  }
  return 0;
}
