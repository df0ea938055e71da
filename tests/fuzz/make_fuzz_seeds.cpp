// Writes valid seed blobs for fuzz_blob_reader into DIR/blob.
#include <cstdio>
#include <random>
#include <string>

#include "tests/core/blob/test_blob_builder.hpp"

namespace {
bool write(const std::string& path, const imbrt::test::Bytes& bytes) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return false;
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  return std::fclose(f) == 0 && ok;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace imbrt;
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_fuzz_seeds DIR\n");
    return 2;
  }
  const std::string dir = std::string(argv[1]) + "/blob";
  test::TestBlob small_float = test::cartpole_float_blob(2);
  small_float.networks = {small_float.networks[2]};
  test::TestBlob small_fixed = test::cartpole_fixed_blob(2);
  small_fixed.networks = {small_fixed.networks[2]};
  test::TestBlob with_bound = test::cartpole_fixed_blob(3);  // the metadata's VE bound block
  with_bound.ve_bound = {1e-4f, 3e-4f, 8e-5f, 7e-4f};
  const bool ok = write(dir + "/cartpole_float.imb", test::encode(test::cartpole_float_blob(1))) &&
                  write(dir + "/cartpole_fixed.imb", test::encode(test::cartpole_fixed_blob(1))) &&
                  write(dir + "/fallback_float.imb", test::encode(small_float)) &&
                  write(dir + "/fallback_fixed.imb", test::encode(small_fixed)) &&
                  write(dir + "/cartpole_fixed_ve_bound.imb", test::encode(with_bound));
  if (!ok) {
    std::fprintf(stderr, "make_fuzz_seeds: error: cannot write into %s\n", dir.c_str());
    return 1;
  }
  return 0;
}
