#pragma once
// What a deploy may switch the cart-pole firmware to (DeployReceiver's
// Target): a blob that parses, whose three networks fit the compiled shapes
// and number type, whose plant id is the firmware's, and whose control
// configuration (period, bridging horizon) is the running one's — the
// control step keeps its configuration and state across a switch; only
// its networks' weights change, in place, between two periods.
#include <cstddef>
#include <cstring>
#include <span>

#include "core/blob/blob_reader.hpp"
#include "core/blob/load_network.hpp"
#include "core/link/messages.hpp"
#include "core/plants/cartpole/runtime.hpp"

namespace imbrt::deploy {

template <class S>
class CartpoleBlobTarget {
 public:
  // `nets` are the networks the control step runs; `builtin` the blob compiled in.
  CartpoleBlobTarget(CartpoleNetworks<S>& nets, std::span<const std::byte> builtin) : nets_(nets), builtin_(builtin) {}

  link::NackReason check(std::span<const std::byte> blob) const {
    BlobView view;
    const Status parsed = parse_blob(blob, view);
    if (parsed == Status::crc_mismatch) return link::NackReason::bad_blob_crc;
    if (parsed == Status::truncated || parsed == Status::size_mismatch) return link::NackReason::truncated;
    if (parsed != Status::ok) return link::NackReason::bad_shape;
    if (check_network<CartpoleActor<S>>(view, Role::actor) != Status::ok ||
        check_network<CartpoleVe<S>>(view, Role::ve) != Status::ok ||
        check_network<CartpoleFallback<S>>(view, Role::fallback) != Status::ok)
      return link::NackReason::bad_shape;
    if (std::memcmp(view.metadata.plant_id.data(), nets_.metadata.plant_id.data(), view.metadata.plant_id.size()) != 0)
      return link::NackReason::bad_plant;
    if (view.metadata.control_period_us != nets_.metadata.control_period_us ||
        view.metadata.bridge_horizon_steps != nets_.metadata.bridge_horizon_steps)
      return link::NackReason::unsupported;
    return link::NackReason::none;
  }

  // Checked by check(): loads all-or-nothing, so it cannot fail here.
  void activate(std::span<const std::byte> blob) { load_cartpole_networks(blob, nets_); }

  std::span<const std::byte> builtin() const { return builtin_; }

 private:
  CartpoleNetworks<S>& nets_;
  std::span<const std::byte> builtin_;
};

}  // namespace imbrt::deploy
