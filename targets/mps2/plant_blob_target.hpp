#pragma once
// What a deploy may switch a plant's firmware to (DeployReceiver's
// Target): a blob that parses, whose three networks fit the compiled shapes
// and number type and can be read in place (format v2, aligned), whose plant
// id is the firmware's, and whose control configuration (period, bridging
// horizon) is the running one's — the control step keeps its configuration
// and state across a switch; only the networks' weight pointers change, in
// place, between two periods.
// The networks read their weights from the blob they were activated with
// (PlantNetworks<P, S, DenseViewT>): that blob (the built-in array, or a committed
// slot) must stay unchanged while it runs. DeployReceiver guarantees it for
// slots: it only ever writes the slot that is not running, and a rollback
// activates another blob before the revoked slot can be reused.
#include <cstddef>
#include <cstring>
#include <span>

#include "core/blob/blob_reader.hpp"
#include "core/blob/load_network.hpp"
#include "core/link/messages.hpp"
#include "core/plants/plant_runtime.hpp"

namespace imbrt::deploy {

// Whether a blob's metadata names plant P (its NUL-padded plant_id field).
template <PlantProfile P>
constexpr bool blob_is_for_plant(const BlobMetadata& m) {
  bool ended = false;
  for (std::size_t i = 0; i < m.plant_id.size(); ++i) {
    ended = ended || P::kPlantId[i] == '\0';
    if (m.plant_id[i] != (ended ? '\0' : P::kPlantId[i])) return false;
  }
  return true;
}

// P: the firmware's plant profile; S: float or Fixed16, its networks' scalar.
template <PlantProfile P, class S>
class PlantBlobTarget {
 public:
  using Networks = PlantNetworks<P, S, DenseViewT>;

  // `nets` are the networks the control step runs; `builtin` the blob compiled in.
  PlantBlobTarget(Networks& nets, std::span<const std::byte> builtin) : nets_(nets), builtin_(builtin) {}

  // Validates with one network view of stack (validate_blob, find_network).
  link::NackReason check(std::span<const std::byte> blob) const {
    BlobSummary summary;
    const Status parsed = validate_blob(blob, summary);
    if (parsed == Status::crc_mismatch) return link::NackReason::bad_blob_crc;
    if (parsed == Status::truncated || parsed == Status::size_mismatch) return link::NackReason::truncated;
    if (parsed != Status::ok) return link::NackReason::bad_shape;
    NetworkView n;
    auto view = [&](Role role) { return find_network(blob, summary, role, n) == Status::ok ? &n : nullptr; };
    Status fits = check_network<decltype(Networks::actor)>(summary.number_type, view(Role::actor));
    if (fits == Status::ok) fits = check_network<decltype(Networks::ve)>(summary.number_type, view(Role::ve));
    if (fits == Status::ok)
      fits = check_network<decltype(Networks::fallback)>(summary.number_type, view(Role::fallback));
    // A valid v1 blob (or one at an odd address) the firmware cannot read in place.
    if (fits == Status::needs_v2_layout || fits == Status::misaligned_blob) return link::NackReason::unsupported;
    if (fits != Status::ok) return link::NackReason::bad_shape;
    const BlobMetadata& m = summary.metadata;
    if (std::memcmp(m.plant_id.data(), nets_.metadata.plant_id.data(), m.plant_id.size()) != 0)
      return link::NackReason::bad_plant;
    if (m.control_period_us != nets_.metadata.control_period_us ||
        m.bridge_horizon_steps != nets_.metadata.bridge_horizon_steps)
      return link::NackReason::unsupported;
    return link::NackReason::none;
  }

  // Checked by check(): binds all-or-nothing, so it cannot fail here. From
  // now on the networks read `blob`.
  void activate(std::span<const std::byte> blob) { load_plant_networks(blob, nets_); }

  std::span<const std::byte> builtin() const { return builtin_; }

 private:
  Networks& nets_;
  std::span<const std::byte> builtin_;
};

}  // namespace imbrt::deploy
