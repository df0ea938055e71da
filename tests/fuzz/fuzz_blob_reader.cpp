// libFuzzer target: any byte string must be parsed without a crash, leak or
// undefined behaviour; whatever parses is loaded into the cart-pole models
// (float and Fixed16) and run. Also checks the all-or-nothing promise: a
// refused load must leave a model byte-for-byte unchanged. Each input is tried
// as given and with its size field and CRC trailer made valid.
#include <array>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <span>
#include <vector>

#include "core/blob/blob_reader.hpp"
#include "core/blob/load_network.hpp"
#include "core/plants/cartpole/profile.hpp"

namespace {

using namespace imbrt;

template <class Model>
struct Slot {
  Model model;
  Model backup;  // what `model` must still be after a refused load
};

template <class Model>
void load_and_check(const BlobView& view, Role role, Slot<Model>& slot) {
  if (load_network(view, role, slot.model) == Status::ok) {
    slot.backup = slot.model;
  } else if (std::memcmp(&slot.model, &slot.backup, sizeof(Model)) != 0) {
    std::abort();  // a refused load changed the model
  }
}

template <class Model>
void run(const Model& m) {
  const float inf = std::numeric_limits<float>::infinity();
  const float values[] = {0.0f, 0.05f, -1.5f, 3e4f, -inf};
  std::array<float, Model::kIn> in{};
  std::array<float, Model::kOut> out{};
  for (float v : values) {
    for (auto& x : in) x = v;
    m.forward(in, out);
  }
}

template <class S>
struct Models {
  Slot<CartpoleActor<S>> actor;
  Slot<CartpoleVe<S>> ve;
  Slot<CartpoleFallback<S>> fallback;
};

template <class S>
void exercise(const BlobView& view, Models<S>& m) {
  load_and_check(view, Role::actor, m.actor);
  load_and_check(view, Role::ve, m.ve);
  load_and_check(view, Role::fallback, m.fallback);
  // The all-or-nothing multi-load must agree with the individual results.
  const Status all = load_networks(view, LoadTarget{Role::actor, m.actor.model}, LoadTarget{Role::ve, m.ve.model},
                                   LoadTarget{Role::fallback, m.fallback.model});
  if (all != Status::ok && (std::memcmp(&m.actor.model, &m.actor.backup, sizeof m.actor.model) != 0 ||
                            std::memcmp(&m.ve.model, &m.ve.backup, sizeof m.ve.model) != 0))
    std::abort();
  run(m.actor.model);
  run(m.ve.model);
  run(m.fallback.model);
  if constexpr (std::is_same_v<S, Fixed16>) {
    std::array<std::int32_t, 5> in{std::numeric_limits<std::int32_t>::max(), std::numeric_limits<std::int32_t>::min(),
                                   0, 1, -1};
    std::array<std::int32_t, 4> out{};
    m.ve.model.forward_q16(in, out);
  }
}

Models<float>* float_models = new Models<float>();
Models<Fixed16>* fixed_models = new Models<Fixed16>();

void parse_and_exercise(std::span<const std::byte> bytes) {
  BlobView view;
  if (parse_blob(bytes, view) != Status::ok) return;
  if (view.number_type == NumberType::float32)
    exercise(view, *float_models);
  else
    exercise(view, *fixed_models);
}

// The same bytes with total_size and the CRC trailer made consistent, so that
// mutations reach the validation steps behind the integrity check.
void parse_sealed_copy(const std::uint8_t* data, std::size_t size) {
  if (size < blob::kMinSize) return;
  std::vector<std::uint8_t> copy(data, data + size);
  const auto total = static_cast<std::uint32_t>(size);
  for (int k = 0; k < 4; ++k) copy[8 + k] = static_cast<std::uint8_t>(total >> (8 * k));
  const std::uint32_t crc = crc32(std::as_bytes(std::span<const std::uint8_t>(copy.data(), size - 4)));
  for (int k = 0; k < 4; ++k) copy[size - 4 + k] = static_cast<std::uint8_t>(crc >> (8 * k));
  parse_and_exercise(std::as_bytes(std::span<const std::uint8_t>(copy)));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  parse_and_exercise(std::as_bytes(std::span<const std::uint8_t>(data, size)));
  parse_sealed_copy(data, size);
  return 0;
}
