#include "blob_test_util.hpp"

#include <filesystem>

namespace blobtest {
namespace {

imb::HostLayer layer(int in, int out, imbrt::Activation act, imbrt::NumberType type, int seed) {
  imb::HostLayer l;
  l.in = in;
  l.out = out;
  l.activation = act;
  const auto n = static_cast<std::size_t>(in * out);
  for (std::size_t k = 0; k < n; ++k) l.weight.push_back(0.01f * static_cast<float>((static_cast<int>(k) * 7 + seed) % 41 - 20));
  for (int o = 0; o < out; ++o) l.bias.push_back(0.125f * static_cast<float>(o - seed % 3));
  if (type == imbrt::NumberType::fixed16) {
    l.weight_frac_bits = 10 + seed % 4;
    l.output_frac_bits = 9 + seed % 5;
    for (std::size_t k = 0; k < n; ++k) l.weight_q.push_back(static_cast<std::int16_t>((static_cast<int>(k) * 131 + seed) % 2001 - 1000));
    for (int o = 0; o < out; ++o) l.bias_q.push_back(-70000 + 12345 * o + seed);
  }
  return l;
}

}  // namespace

imb::HostBlob make_small_blob(imbrt::NumberType type) {
  imb::HostBlob b;
  b.number_type = type;
  b.plant_id = "plant-id-16bytes";  // exactly fills the field: no terminating NUL
  b.control_period_us = 12345;
  b.bridge_horizon_steps = 7;
  b.action_scale = 2.5f;
  b.provenance = std::string(96, 'p');

  imb::HostNetwork actor;
  actor.role = imbrt::Role::actor;
  actor.input_frac_bits = type == imbrt::NumberType::fixed16 ? 12 : 0;
  actor.layers = {layer(3, 5, imbrt::Activation::relu, type, 1), layer(5, 2, imbrt::Activation::tanh, type, 2)};
  actor.input_offset = {0.5f, -1.0f, 2.0f};
  actor.input_scale = {1.5f, 0.25f, -3.0f};
  actor.output_scale = {4.0f, 0.5f};
  actor.output_offset = {-0.75f, 0.125f};

  imb::HostNetwork ve;
  ve.role = imbrt::Role::ve;
  ve.residual = true;
  ve.input_frac_bits = type == imbrt::NumberType::fixed16 ? 11 : 0;
  ve.layers = {layer(4, 3, imbrt::Activation::identity, type, 3)};
  ve.input_offset = {0.0f, 1.0f, 2.0f, 3.0f};
  ve.input_scale = {1.0f, 2.0f, 4.0f, 8.0f};
  ve.output_scale = {0.1f, 0.2f, 0.3f};
  ve.output_offset = {0.01f, 0.02f, 0.03f};

  b.networks = {actor, ve};
  return b;
}

std::string temp_dir(const std::string& test_name) {
  const auto dir = std::filesystem::path(IMB_TEST_TMP_DIR) / test_name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

std::vector<std::uint8_t> with_byte_flipped(std::vector<std::uint8_t> bytes, std::size_t at) {
  bytes.at(at) ^= 0x5Au;
  return bytes;
}

}  // namespace blobtest
