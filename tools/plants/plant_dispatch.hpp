#pragma once
// Selecting a plant by plant_id (`--plant NAME`, a blob's plant_id, a run's
// run.plant): the registered plants (tools/plants/plant_registry.hpp) as a
// compile-time list, since every plant's networks are compile-time shaped.
//   visit_plant(id, f)  calls f.template operator()<Plant>() for the plant
//                       with this id; an unknown id throws UnknownPlant
//                       naming the known ones
//   known_plant(id, src) the id, checked (UnknownPlant "SRC: unknown plant ...")
//   plant_ids()         the registered ids, registration order
//   default_plant_id()  the first registered (every command's default)
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "tools/common/cli_error.hpp"
#include "tools/common/quoted_text.hpp"
#include "tools/plants/plant_registry.hpp"

namespace imb::plants {

// An id that names no registered plant is a usage error (exit 2) by its
// type, so no command converts it: such an id comes from the command line
// (--plant, --set plant.id). An id read from a file (a blob's plant_id, a
// config's plant.id) is checked with is_plant first and refused naming the file.
struct UnknownPlant : cli::UsageError {
  using cli::UsageError::UsageError;
};

namespace detail {
template <class... Ps>
std::vector<std::string> ids(PlantList<Ps...>) {
  return {std::string(Ps::kId)...};
}
template <class F, class First, class... Rest>
decltype(auto) visit(std::string_view id, F&& f, PlantList<First, Rest...>);
}  // namespace detail

inline std::vector<std::string> plant_ids() { return detail::ids(Registered{}); }

inline std::string default_plant_id() { return plant_ids().front(); }

// The registered ids, comma-separated: for error messages and --help.
inline std::string plant_id_list() {
  std::string s;
  for (const std::string& id : plant_ids()) s += (s.empty() ? "" : ", ") + id;
  return s;
}

inline bool is_plant(std::string_view id) {
  for (const std::string& known : plant_ids())
    if (known == id) return true;
  return false;
}

// `source`: what named the id (e.g. "--plant"), the message's prefix.
[[noreturn]] inline void unknown_plant(std::string_view id, std::string_view source = {}) {
  throw UnknownPlant((source.empty() ? std::string() : std::string(source) + ": ") + "unknown plant " +
                     quoted_text(std::string(id)) + " (known plants: " + plant_id_list() + ")");
}

inline const std::string& known_plant(const std::string& id, std::string_view source) {
  if (!is_plant(id)) unknown_plant(id, source);
  return id;
}

namespace detail {
template <class F, class First, class... Rest>
decltype(auto) visit(std::string_view id, F&& f, PlantList<First, Rest...>) {
  if (id == First::kId) return std::forward<F>(f).template operator()<First>();
  if constexpr (sizeof...(Rest) == 0) unknown_plant(id);
  else return visit(id, std::forward<F>(f), PlantList<Rest...>{});
}
}  // namespace detail

template <class F>
decltype(auto) visit_plant(std::string_view id, F&& f) {
  return detail::visit(id, std::forward<F>(f), Registered{});
}

}  // namespace imb::plants
