#pragma once
// The self-test's corrupted blob (fw_core_selftest.cpp; its host twin is
// tests/targets/test_selftest_corruption.cpp): one byte of a good blob changed
// so that only the load stage can refuse it. The actor's output activation
// becomes a different, valid code and the CRC trailer is recomputed, so the
// reader accepts the blob and load_network must refuse it (shape_mismatch:
// the compiled actor ends in tanh). No heap; works in place on a RAM copy.
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/blob/blob_reader.hpp"
#include "core/base/byte_io.hpp"
#include "core/base/crc32.hpp"
#include "core/base/status.hpp"

namespace mps2 {

// Rewrites `blob` (a valid blob with an actor) in place; returns false if it
// cannot (the blob does not parse or has no actor).
inline bool corrupt_actor_activation_behind_valid_crc(std::span<std::byte> blob) {
  imbrt::BlobView view;
  if (imbrt::parse_blob(blob, view) != imbrt::Status::ok || blob.size() < 4) return false;
  const imbrt::NetworkView* actor = view.find(imbrt::Role::actor);
  if (actor == nullptr) return false;
  // The normalisation vectors follow the record's header and layer descriptors.
  const std::size_t record = static_cast<std::size_t>(actor->input_offset.data() - blob.data()) -
                             imbrt::blob::kNetworkHeaderSize -
                             imbrt::blob::kLayerDescriptorSize * static_cast<std::size_t>(actor->layer_count);
  const std::size_t activation = record + imbrt::blob::kNetworkHeaderSize +
                                 imbrt::blob::kLayerDescriptorSize * static_cast<std::size_t>(actor->layer_count - 1) +
                                 imbrt::blob::layer::kActivation;
  const auto old_code = static_cast<std::uint8_t>(blob[activation]);
  blob[activation] = static_cast<std::byte>(old_code == 0 ? 1 : 0);  // identity <-> relu: valid, but not the model's
  const std::size_t crc_at = blob.size() - 4;
  const std::uint32_t crc = imbrt::crc32(blob.first(crc_at));
  imbrt::le::put_u32(blob, crc_at, crc);
  return true;
}

}  // namespace mps2
