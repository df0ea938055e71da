#pragma once
// Weight blob formats v1 and v2 (docs/blob-format.md): the one owner of the
// layout. The reader (blob_reader.hpp) and the host encoder
// (tools/blob/blob_encode.cpp) both take every magic number, size, field
// offset, padding rule and wire code from here. All fields are little-endian
// (core/base/byte_io.hpp). v1 is packed (no padding); v2 pads every array to
// kArrayAlignment and every int16 weight row to kFixed16RowMultiple values,
// so kernels can read the weights in place (32-bit loads of weight pairs).
#include <array>
#include <cstddef>
#include <cstdint>

#include "core/nn/activation.hpp"  // layer activation codes: imbrt::Activation

namespace imbrt {

// Wire values of the header's number_type and the record's role.
enum class NumberType : std::uint8_t { float32 = 0, fixed16 = 1 };
enum class Role : std::uint8_t { actor = 1, ve = 2, fallback = 3, critic = 4 };

constexpr bool is_valid_number_type(std::uint8_t code) { return code <= 1; }
constexpr bool is_valid_role(std::uint8_t code) { return code >= 1 && code <= 4; }

constexpr const char* to_string(Role r) {
  switch (r) {
    case Role::actor: return "actor";
    case Role::ve: return "ve";
    case Role::fallback: return "fallback";
    case Role::critic: return "critic";
  }
  return "?";
}

inline constexpr int kMaxNetworks = 8;
inline constexpr int kMaxLayers = 8;
inline constexpr int kMaxDim = 256;

namespace blob {

inline constexpr std::array<std::uint8_t, 4> kMagic = {0x49, 0x4D, 0x42, 0x52};  // "IMBR"
inline constexpr std::uint16_t kFormatVersion = 2;     // what the encoder writes
inline constexpr std::uint16_t kOldestFormatVersion = 1;  // still read (copy-loading only)
// The first version with aligned arrays and padded int16 rows: what reading in place needs.
inline constexpr std::uint16_t kFirstAlignedFormatVersion = 2;
constexpr bool has_aligned_layout(std::uint16_t v) { return v >= kFirstAlignedFormatVersion; }
constexpr bool is_readable_version(std::uint16_t v) { return v >= kOldestFormatVersion && v <= kFormatVersion; }

// v2 alignment: every array of a record (normalisation vectors, weights,
// biases) starts at a multiple of kArrayAlignment bytes from the blob's start
// (zero padding after each array), and int16 weight rows are padded with zero
// weights to a multiple of kFixed16RowMultiple values (word pairs for SMLAD,
// blocks of 4 for the kernels). A v2 blob viewed in place must itself start
// at a multiple of kArrayAlignment (Status::misaligned_blob).
inline constexpr std::size_t kArrayAlignment = 8;
inline constexpr int kFixed16RowMultiple = 4;
constexpr std::size_t array_alignment(std::uint16_t version) { return has_aligned_layout(version) ? kArrayAlignment : 1; }
constexpr std::uint64_t padded_bytes(std::uint16_t version, std::uint64_t bytes) {
  const std::uint64_t a = array_alignment(version);  // a power of two: a mask, no 64-bit division
  return (bytes + a - 1) & ~(a - 1);
}

// Block sizes: header, metadata (its fixed part; the VE bound extends it),
// trailer; records follow the metadata.
inline constexpr std::size_t kHeaderSize = 32;
inline constexpr std::size_t kMetadataSize = 128;
inline constexpr std::size_t kCrcSize = 4;
inline constexpr std::size_t kMinSize = kHeaderSize + kMetadataSize + kCrcSize;  // 164
inline constexpr std::size_t kNetworkHeaderSize = 16;
inline constexpr std::size_t kLayerDescriptorSize = 8;

// Header fields (offsets from the start of the blob); [20, 32) is reserved, zero.
namespace header {
inline constexpr std::size_t kMagic = 0;          // u8[4]
inline constexpr std::size_t kVersion = 4;        // u16
inline constexpr std::size_t kHeaderSize = 6;     // u16, = blob::kHeaderSize
inline constexpr std::size_t kTotalSize = 8;      // u32, whole blob including the CRC
inline constexpr std::size_t kNumberType = 12;    // u8, NumberType
inline constexpr std::size_t kNetworkCount = 13;  // u8, 1..kMaxNetworks
inline constexpr std::size_t kReserved0 = 14;     // u16, zero
inline constexpr std::size_t kMetadataSize = 16;  // u32, = blob::metadata_size(ve_bound_dim)
inline constexpr std::size_t kReserved1 = 20;     // u32 × 3, zero
inline constexpr std::size_t kReserved1Words = 3;
}  // namespace header

// Metadata fields (offsets within the metadata block, which starts at kHeaderSize).
namespace metadata {
inline constexpr std::size_t kPlantId = 0;            // char[16], NUL-padded, 1..16 bytes
inline constexpr std::size_t kPlantIdSize = 16;
inline constexpr std::size_t kControlPeriodUs = 16;   // u32
inline constexpr std::size_t kBridgeHorizonSteps = 20;  // u16
inline constexpr std::size_t kVeBoundDim = 22;        // u16, 0 (no bound) or the VE's output_dim
inline constexpr std::size_t kActionScale = 24;       // f32
inline constexpr std::size_t kReserved1 = 28;         // u32, zero
inline constexpr std::size_t kProvenance = 32;        // char[96], NUL-padded, 0..96 bytes
inline constexpr std::size_t kProvenanceSize = 96;
static_assert(kProvenance + kProvenanceSize == kMetadataSize);
// The VE's calibrated one-step error bound: f32 ve_bound[ve_bound_dim] right
// after the fixed part, then zero padding to a multiple of 16 bytes, so the
// records start as aligned as they do without it.
inline constexpr std::size_t kVeBound = kMetadataSize;
inline constexpr std::size_t kVeBoundAlign = 16;
}  // namespace metadata

// At most this many bound entries (the state dimension of the plant; the
// BlobMetadata copy of the bound is this size on the firmware's stack).
inline constexpr int kMaxVeBoundDim = 16;

// Bytes of the bound block with its padding, of the whole metadata block, and
// where the first network record starts: derived from ve_bound_dim alone.
constexpr std::size_t ve_bound_bytes(std::size_t dim) {
  return (4 * dim + metadata::kVeBoundAlign - 1) / metadata::kVeBoundAlign * metadata::kVeBoundAlign;
}
constexpr std::size_t metadata_size(std::size_t ve_bound_dim) { return kMetadataSize + ve_bound_bytes(ve_bound_dim); }
constexpr std::size_t first_record(std::size_t ve_bound_dim) { return kHeaderSize + metadata_size(ve_bound_dim); }
static_assert(first_record(0) == 160 && first_record(4) == 176 && first_record(kMaxVeBoundDim) % 16 == 0);

// Network record header (offsets from the start of the record).
namespace record {
inline constexpr std::size_t kRole = 0;           // u8, Role
inline constexpr std::size_t kLayerCount = 1;     // u8, 1..kMaxLayers
inline constexpr std::size_t kFlags = 2;          // u8, bit 0: residual; other bits zero
inline constexpr std::size_t kInputFracBits = 3;  // i8, fixed16 only (else 0)
inline constexpr std::size_t kInputDim = 4;       // u16
inline constexpr std::size_t kOutputDim = 6;      // u16
inline constexpr std::size_t kRecordSize = 8;     // u32, the whole record
inline constexpr std::size_t kReserved = 12;      // u32, zero
inline constexpr std::uint8_t kResidualFlag = 1;
}  // namespace record

// Layer descriptor (offsets from the start of the descriptor), one per layer
// after the record header; then f32 input_offset, input_scale [input_dim],
// output_scale, output_offset [output_dim]; then per layer weight
// [out][weight_row_stride] (f32 or i16) and bias [out] (f32 or i32), each
// array padded per padded_bytes.
namespace layer {
inline constexpr std::size_t kIn = 0;              // u16
inline constexpr std::size_t kOut = 2;             // u16
inline constexpr std::size_t kActivation = 4;      // u8, Activation
inline constexpr std::size_t kWeightFracBits = 5;  // i8, fixed16 only (else 0)
inline constexpr std::size_t kOutputFracBits = 6;  // i8, fixed16 only (else 0)
inline constexpr std::size_t kReserved = 7;        // u8, zero
}  // namespace layer

// Q-format range of every frac-bits field of a fixed16 blob.
inline constexpr int kMaxFracBits = 15;
constexpr bool frac_ok(int frac_bits) { return frac_bits >= 0 && frac_bits <= kMaxFracBits; }

// Metadata ranges (docs/blob-format.md, "Metadata"). The period and horizon
// bounds keep period × horizon (the bridging horizon in µs ticks) below 2^31,
// so it fits a 32-bit tick count with half the counter range to spare.
inline constexpr std::uint32_t kMinControlPeriodUs = 100;        // 10 kHz
inline constexpr std::uint32_t kMaxControlPeriodUs = 1'000'000;  // 1 Hz
inline constexpr std::uint16_t kMaxBridgeHorizonSteps = 1000;
static_assert(std::uint64_t{kMaxControlPeriodUs} * kMaxBridgeHorizonSteps < (std::uint64_t{1} << 31));

constexpr std::size_t weight_bytes(NumberType t) { return t == NumberType::float32 ? 4 : 2; }
inline constexpr std::size_t kBiasBytes = 4;        // f32 or i32
inline constexpr std::size_t kNormValueBytes = 4;   // f32

// Values per stored weight row: `in`, or in v2 fixed16 `in` rounded up to
// kFixed16RowMultiple (the rest of the row is zero weights).
constexpr int weight_row_stride(std::uint16_t version, NumberType t, int in) {
  if (!has_aligned_layout(version) || t != NumberType::fixed16) return in;
  return (in + kFixed16RowMultiple - 1) / kFixed16RowMultiple * kFixed16RowMultiple;
}

// Bytes of each part of a record as stored (padding included).
constexpr std::uint64_t norm_vector_bytes(std::uint16_t version, int dim) {
  return padded_bytes(version, kNormValueBytes * static_cast<std::uint64_t>(dim));
}
constexpr std::uint64_t weight_array_bytes(std::uint16_t version, NumberType t, int in, int out) {
  return padded_bytes(version, static_cast<std::uint64_t>(weight_row_stride(version, t, in)) *
                                   static_cast<std::uint64_t>(out) * weight_bytes(t));
}
constexpr std::uint64_t bias_array_bytes(std::uint16_t version, int out) {
  return padded_bytes(version, kBiasBytes * static_cast<std::uint64_t>(out));
}

// Bytes of one network record's fixed part (header, descriptors, the four
// normalisation vectors) and of one layer's payload. The header and
// descriptors are multiples of 8 bytes, so v2 arrays stay aligned.
constexpr std::uint64_t record_fixed_bytes(std::uint16_t version, int input_dim, int output_dim, int layer_count) {
  return kNetworkHeaderSize + kLayerDescriptorSize * static_cast<std::uint64_t>(layer_count) +
         2u * norm_vector_bytes(version, input_dim) + 2u * norm_vector_bytes(version, output_dim);
}
constexpr std::uint64_t layer_payload_bytes(std::uint16_t version, NumberType t, int in, int out) {
  return weight_array_bytes(version, t, in, out) + bias_array_bytes(version, out);
}
static_assert(first_record(0) % kArrayAlignment == 0 && metadata::kVeBoundAlign % kArrayAlignment == 0 &&
              kNetworkHeaderSize % kArrayAlignment == 0 && kLayerDescriptorSize % kArrayAlignment == 0);

// The largest blob the format can describe: kMaxNetworks records of kMaxLayers
// float32 kMaxDim x kMaxDim layers (float32 and the padded v2 layout are the
// larger choices), the longest VE bound and the CRC. A host tool refuses a
// larger file before reading it (tools/common/input_file.hpp).
constexpr std::uint64_t max_blob_bytes(std::uint16_t version) {
  const std::uint64_t record = record_fixed_bytes(version, kMaxDim, kMaxDim, kMaxLayers) +
                               kMaxLayers * layer_payload_bytes(version, NumberType::float32, kMaxDim, kMaxDim);
  return first_record(kMaxVeBoundDim) + kMaxNetworks * record + kCrcSize;
}
inline constexpr std::uint64_t kMaxBlobBytes = max_blob_bytes(kFormatVersion);
static_assert(kMaxBlobBytes >= max_blob_bytes(kOldestFormatVersion) && kMaxBlobBytes < (std::uint64_t{1} << 32),
              "the header's u32 total_size must be able to hold every blob");

}  // namespace blob
}  // namespace imbrt
