#include "tools/blob/plant_shapes.hpp"

#include "tools/plants/lqr_fallback.hpp"
#include "tools/plants/plant_dispatch.hpp"

namespace imb {

std::string describe(const NetworkShape& shape) {
  std::string s = std::to_string(shape.input_dim());
  for (const LayerShape& l : shape.layers) s += "->" + std::to_string(l.out) + " " + imbrt::to_string(l.activation);
  return s;
}

PlantShapes plant_shapes_named(std::string_view name) {
  return plants::visit_plant(name, []<class P>() {
    PlantShapes s = plant_shapes_of<typename P::Profile>();
    // The trainer's default fallback (tools/plants/lqr_fallback.hpp), a = w · s.
    for (double w : plants::default_lqr_fallback_weights<P>()) s.linear_fallback_gains.push_back(static_cast<float>(w));
    return s;
  });
}

PlantShapes plant_runtime_shapes(std::string_view name) {
  return plants::visit_plant(name, []<class P>() { return plant_shapes_of<typename P::Profile>(); });
}

}  // namespace imb
