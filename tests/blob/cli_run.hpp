#pragma once
// Runs the built `imb` (IMB_EXECUTABLE) in a shell with stdin, stdout and
// stderr through files, for the blob CLI tests (test_cli*.cpp).
#include <sys/wait.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "blob_test_util.hpp"
#include "core/base/crc32.hpp"
#include "tools/blob/blob_codec.hpp"
#include "tests/support/test_files.hpp"

namespace clitest {

using imb_test::slurp;

inline const std::string kData = IMB_TEST_DATA_DIR;
inline const std::string kFloatBlob = kData + "/example_actor_float.imb";
inline const std::string kFixedBlob = kData + "/example_actor_fixed.imb";

struct CliRun {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

inline CliRun imb(const std::string& args, const std::string& dir, const std::string& stdin_text = "") {
  const std::string in = dir + "/stdin.txt", out = dir + "/stdout.txt", err = dir + "/stderr.txt";
  std::ofstream(in) << stdin_text;
  const std::string cmd = std::string("'") + IMB_EXECUTABLE + "' " + args + " <'" + in + "' >'" + out + "' 2>'" + err + "'";
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

inline bool contains(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

inline std::string write_bytes(const std::string& dir, const std::string& name, const std::vector<std::uint8_t>& b) {
  imb::write_file(dir + "/" + name, b);
  return dir + "/" + name;
}

inline std::vector<std::uint8_t> with_fixed_crc(std::vector<std::uint8_t> b) {
  const std::uint32_t crc = imbrt::crc32(std::as_bytes(std::span(b).first(b.size() - 4)));
  for (int i = 0; i < 4; ++i) b[b.size() - 4 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  return b;
}

}  // namespace clitest
