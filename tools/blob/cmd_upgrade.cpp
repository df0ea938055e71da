// imb blob upgrade IN OUT [--format-version N]: rewrites a blob in the current format version
// (v1 -> v2: aligned arrays, padded int16 rows, docs/blob-format.md), checked
// to carry the same values bit for bit; OUT is written whole or not at all.
#include <cstdio>

#include "tools/blob/blob_cli.hpp"
#include "tools/blob/blob_codec.hpp"

namespace imb {

int run_upgrade(const UpgradeOptions& opt) {
  const auto bytes = read_file(opt.in);
  const std::vector<std::uint8_t> upgraded = upgrade_blob(bytes, opt.in, static_cast<std::uint16_t>(opt.format_version));
  write_file(opt.out, upgraded);
  std::printf("wrote %s: format v%u -> v%u, %zu -> %zu bytes, same values\n", opt.out.c_str(),
              static_cast<unsigned>(blob_version(bytes)), static_cast<unsigned>(blob_version(upgraded)), bytes.size(),
              upgraded.size());
  return 0;
}

}  // namespace imb
