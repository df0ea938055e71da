#include "tools/blob/plant_shapes.hpp"

namespace imb {

std::string describe(const NetworkShape& shape) {
  std::string s = std::to_string(shape.input_dim());
  for (const LayerShape& l : shape.layers) s += "->" + std::to_string(l.out) + " " + imbrt::to_string(l.activation);
  return s;
}

}  // namespace imb
