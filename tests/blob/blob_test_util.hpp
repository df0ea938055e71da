#pragma once
// Shared fixtures for the blob-tool tests: small hand-made blobs whose every
// field has a distinctive value, and paths handed in by CMake.
#include <cstdint>
#include <string>
#include <vector>

#include "tools/blob/host_blob.hpp"

namespace blobtest {

// Two networks (actor 3→5 ReLU→2 tanh; residual VE 4→3 identity) with
// distinct values in every field, in the given number type.
imb::HostBlob make_small_blob(imbrt::NumberType type);

// A fresh, empty directory under the build tree's temp area.
std::string temp_dir(const std::string& test_name);

std::vector<std::uint8_t> with_byte_flipped(std::vector<std::uint8_t> bytes, std::size_t at);

}  // namespace blobtest
