#pragma once
// Host blob codec: HostBlob <-> bytes per docs/blob-format.md, plus file I/O.
// Decoding is done by core's reader (imbrt::parse_blob) so that the host tools
// and the runtime share one definition of a valid blob.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/base/status.hpp"
#include "tools/blob/host_blob.hpp"

namespace imb {

// Serialises `blob` (float32: HostLayer::weight/bias; fixed16: weight_q/bias_q
// and the frac-bit fields), header, metadata and CRC-32 included. Throws
// std::invalid_argument naming the field when the HostBlob is inconsistent
// (vector sizes, layer chain, counts, text lengths, Q-format range) — that is
// a programming error in the producer, not a property of a file.
std::vector<std::uint8_t> encode_blob(const HostBlob& blob);

// Validates `bytes` with imbrt::parse_blob and fills `out`. For fixed16 blobs
// both weight_q/bias_q and the dequantised float weight/bias are filled (the
// floats are what `inspect` reports statistics on). On failure `out` is left
// unchanged and the core Status says which check failed.
imbrt::Status decode_blob(std::span<const std::uint8_t> bytes, HostBlob& out);

// Whole-file helpers; throw std::runtime_error "cannot open/read/write PATH: reason".
std::vector<std::uint8_t> read_file(const std::string& path);

struct OutputFile {
  std::string path;
  std::span<const std::uint8_t> bytes;
};
// Writes every file to a temporary name next to it, then renames them all
// into place; on any failure the temporaries are removed and no target is
// touched (a rename failing after an earlier one succeeded is the one case
// that can leave a subset renamed: each renamed file is still complete).
void write_files_atomically(const std::vector<OutputFile>& files);
void write_file(const std::string& path, std::span<const std::uint8_t> bytes);  // one file, atomically

}  // namespace imb
