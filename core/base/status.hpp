#pragma once
// Every fallible operation in core/ returns a Status. No exceptions, ever.
#include <cstdint>

namespace imbrt {

enum class Status : std::uint8_t {
  ok = 0,
  // Blob parsing (see docs/blob-format.md, "Validation").
  truncated,
  bad_magic,
  unsupported_version,
  size_mismatch,
  crc_mismatch,
  bad_header,
  bad_role,
  duplicate_role,
  bad_activation,
  bad_q_format,
  non_finite,
  shape_mismatch,
  // Loading a parsed blob into a compiled model.
  missing_network,
  number_type_mismatch,
  // Runtime / control loop.
  invalid_argument,
  not_loaded,
  // Blob parsing, appended so that earlier codes keep their values.
  bad_metadata,  // control_period_us, bridge_horizon_steps or action_scale out of range
  bad_text,      // plant_id / provenance: not NUL-padded, printable UTF-8
  bad_ve_bound,  // VE error bound: dimension not the VE's, or a value not finite and >= 0
  bad_padding,   // v2: a padding byte (after an array, or a weight row's padding) is not zero
  // Binding a model to the blob's weights in place (load_network.hpp).
  needs_v2_layout,  // a v1 blob: no alignment or row padding guarantee, copy-load it or `imb blob upgrade` it
  misaligned_blob,  // the blob does not start at a multiple of blob::kArrayAlignment bytes
};

constexpr const char* to_string(Status s) {
  switch (s) {
    case Status::ok: return "ok";
    case Status::truncated: return "truncated";
    case Status::bad_magic: return "bad_magic";
    case Status::unsupported_version: return "unsupported_version";
    case Status::size_mismatch: return "size_mismatch";
    case Status::crc_mismatch: return "crc_mismatch";
    case Status::bad_header: return "bad_header";
    case Status::bad_role: return "bad_role";
    case Status::duplicate_role: return "duplicate_role";
    case Status::bad_activation: return "bad_activation";
    case Status::bad_q_format: return "bad_q_format";
    case Status::non_finite: return "non_finite";
    case Status::shape_mismatch: return "shape_mismatch";
    case Status::missing_network: return "missing_network";
    case Status::number_type_mismatch: return "number_type_mismatch";
    case Status::invalid_argument: return "invalid_argument";
    case Status::not_loaded: return "not_loaded";
    case Status::bad_metadata: return "bad_metadata";
    case Status::bad_text: return "bad_text";
    case Status::bad_ve_bound: return "bad_ve_bound";
    case Status::bad_padding: return "bad_padding";
    case Status::needs_v2_layout: return "needs_v2_layout";
    case Status::misaligned_blob: return "misaligned_blob";
  }
  return "unknown";
}

}  // namespace imbrt
