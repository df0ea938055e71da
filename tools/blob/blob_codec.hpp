#pragma once
// Host blob codec: HostBlob <-> bytes per docs/blob-format.md, plus file I/O.
// Decoding is done by core's reader (imbrt::parse_blob) so that the host tools
// and the runtime share one definition of a valid blob.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/base/status.hpp"
#include "core/blob/format.hpp"
#include "tools/blob/host_blob.hpp"

namespace imb {

// Serialises `blob` (float32: HostLayer::weight/bias; fixed16: weight_q/bias_q
// and the frac-bit fields), header, metadata and CRC-32 included. Throws
// std::invalid_argument naming the field when the HostBlob is inconsistent
// (vector sizes, layer chain, counts, text lengths, Q-format range) — that is
// a programming error in the producer, not a property of a file.
// `version`: the current format (v2: aligned, in-place readable) unless a
// test or an older reader needs v1.
std::vector<std::uint8_t> encode_blob(const HostBlob& blob, std::uint16_t version = imbrt::blob::kFormatVersion);

// Validates `bytes` with imbrt::parse_blob and fills `out`. For fixed16 blobs
// both weight_q/bias_q and the dequantised float weight/bias are filled (the
// floats are what `inspect` reports statistics on). On failure `out` is left
// unchanged and the core Status says which check failed.
imbrt::Status decode_blob(std::span<const std::uint8_t> bytes, HostBlob& out);

// decode_blob for a file the user named: its contents, or std::runtime_error
// "NAME: invalid blob (STATUS)".
HostBlob decode_named_blob(std::span<const std::uint8_t> bytes, const std::string& name);

// The format version in a blob's header (0 if too short to have one).
std::uint16_t blob_version(std::span<const std::uint8_t> bytes);

// A blob's identity: the CRC-32 trailer it stores, which the device reports
// (docs/link-protocol.md); 0 if too short to have one. (The CRC-32 of a whole
// intact blob is always the residue 0x2144DF1C, so it names no blob.)
std::uint32_t blob_crc_trailer(std::span<const std::uint8_t> bytes);

// Every field, weight and Q-format equal, floats bit for bit.
bool same_contents(const HostBlob& a, const HostBlob& b);

// A valid blob in format `version` (default the current one): the same bytes
// if it already is, else re-encoded and checked to decode to the same
// contents. Throws std::runtime_error naming `name` when the input is not a
// valid blob, std::invalid_argument for an unknown version.
std::vector<std::uint8_t> upgrade_blob(std::span<const std::uint8_t> bytes, const std::string& name,
                                       std::uint16_t version = imbrt::blob::kFormatVersion);

// Whole-file helpers; throw std::runtime_error "cannot open/read/write PATH: reason".
// read_file reads a blob under the input policy (tools/common/input_file.hpp:
// a regular file no larger than the format allows); write_file is atomic (tools/common/atomic_file.hpp, which also stages several files).
std::vector<std::uint8_t> read_file(const std::string& path);
void write_file(const std::string& path, std::span<const std::uint8_t> bytes);

}  // namespace imb
