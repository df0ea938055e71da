#pragma once
// Activation functions a layer may end with. The numeric values are the
// blob format's layer-descriptor codes (docs/blob-format.md).
#include <cstdint>

namespace imbrt {

enum class Activation : std::uint8_t { identity = 0, relu = 1, tanh = 2 };

constexpr bool is_valid_activation(std::uint8_t code) { return code <= 2; }

constexpr const char* to_string(Activation a) {
  switch (a) {
    case Activation::identity: return "identity";
    case Activation::relu: return "relu";
    case Activation::tanh: return "tanh";
  }
  return "?";
}

}  // namespace imbrt
