// Writes the synthetic cart-pole blob (synthetic_blob.hpp) to a file, for
// trying `imb campaign` without a trained blob:  make_synthetic_blob OUT.imb
#include <cstdio>
#include <exception>

#include "tests/targets/synthetic_blob.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_synthetic_blob OUT.imb\n");
    return 2;
  }
  try {
    imb::write_file(argv[1], imb::encode_blob(imbrt::test::synthetic_cartpole_blob()));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_synthetic_blob: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
