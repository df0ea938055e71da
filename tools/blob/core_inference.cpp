#include "tools/blob/core_inference.hpp"

#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

#include "core/blob/blob_reader.hpp"
#include "core/blob/load_network.hpp"
#include "tools/plants/plant_dispatch.hpp"

namespace imb {
namespace {

template <class Model>
InputRows run_model(const imbrt::BlobView& view, imbrt::Role role, const InputRows& rows) {
  auto model = std::make_unique<Model>();  // tens of KB of weights: keep them off the stack
  const imbrt::Status st = imbrt::load_network(view, role, *model);
  if (st != imbrt::Status::ok)
    throw std::runtime_error(std::string("core load_network failed: ") + imbrt::to_string(st));
  InputRows out;
  out.reserve(rows.size());
  std::array<float, Model::kIn> in{};
  std::array<float, Model::kOut> y{};
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (rows[r].size() != static_cast<std::size_t>(Model::kIn))
      throw std::invalid_argument("row " + std::to_string(r + 1) + " has " + std::to_string(rows[r].size()) +
                                  " values, the network takes " + std::to_string(Model::kIn));
    std::copy(rows[r].begin(), rows[r].end(), in.begin());
    model->forward(in, y);
    out.emplace_back(y.begin(), y.end());
  }
  return out;
}

template <class Profile, class S>
InputRows run_typed(const imbrt::BlobView& view, Role role, const InputRows& rows) {
  switch (role) {
    case Role::actor: return run_model<typename Profile::template Actor<S>>(view, imbrt::Role::actor, rows);
    case Role::ve: return run_model<typename Profile::template Ve<S>>(view, imbrt::Role::ve, rows);
    case Role::fallback: return run_model<typename Profile::template Fallback<S>>(view, imbrt::Role::fallback, rows);
    case Role::critic: break;
  }
  throw std::invalid_argument("core has no compiled model for the critic role");
}

}  // namespace

InputRows run_core_network(std::span<const std::uint8_t> bytes, Role role, const InputRows& rows) {
  imbrt::BlobView view;
  const imbrt::Status st = imbrt::parse_blob(std::as_bytes(bytes), view);
  if (st != imbrt::Status::ok)
    throw std::runtime_error(std::string("invalid blob: check failed: ") + imbrt::to_string(st));
  const std::string_view id(view.metadata.plant_id.data(),
                            strnlen(view.metadata.plant_id.data(), view.metadata.plant_id.size()));
  if (!plants::is_plant(id))
    throw std::runtime_error("blob is for plant " + quoted_text(std::string(id)) +
                             ", which is not registered (known plants: " + plants::plant_id_list() + ")");
  return plants::visit_plant(id, [&]<class P>() {
    using Profile = typename P::Profile;
    if (view.number_type == imbrt::NumberType::fixed16) return run_typed<Profile, imbrt::Fixed16>(view, role, rows);
    return run_typed<Profile, float>(view, role, rows);
  });
}

}  // namespace imb
