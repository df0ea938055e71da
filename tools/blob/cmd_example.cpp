// imb blob example OUT [--seed N] [--plant NAME]: writes the seeded,
// untrained example blob in the plant's shapes.
#include <cstdio>

#include "tools/blob/blob_cli.hpp"
#include "tools/blob/blob_codec.hpp"
#include "tools/blob/example_blob.hpp"
#include "tools/plants/plant_option.hpp"

namespace imb {

int run_example(const ExampleOptions& opt) {
  const auto bytes = encode_blob(make_example_blob(opt.seed, plants::plant_or_default(opt.plant)));
  write_file(opt.out, bytes);
  std::printf("wrote %s (%zu bytes, float32, actor+ve+fallback, seed %llu)\n", opt.out.c_str(), bytes.size(),
              static_cast<unsigned long long>(opt.seed));
  return 0;
}

}  // namespace imb
