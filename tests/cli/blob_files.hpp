#pragma once
// A blob written into a test's folder, for the CLI tests that hand imb a
// blob they built (tools/blob/blob_codec.hpp's encoder, its atomic write).
#include <filesystem>
#include <string>

#include "tools/blob/blob_codec.hpp"

namespace imb_test {

inline std::string write_blob(const std::filesystem::path& dir, const std::string& name, const imb::HostBlob& blob) {
  const std::string path = (dir / name).string();
  imb::write_file(path, imb::encode_blob(blob));
  return path;
}

}  // namespace imb_test
