// read_file / write_file: whole-file I/O with errors that name the path; the
// read goes through the one input policy (tools/common/input_file.hpp), the
// write through the one atomic writer (tools/common/atomic_file.hpp).
#include <string_view>

#include "tools/blob/blob_codec.hpp"
#include "tools/common/atomic_file.hpp"
#include "tools/common/input_file.hpp"

namespace imb {

std::vector<std::uint8_t> read_file(const std::string& path) { return read_input_bytes(path, input_kind::kBlob); }

void write_file(const std::string& path, std::span<const std::uint8_t> bytes) {
  write_file_atomically(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace imb
