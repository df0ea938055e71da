#include "tests/core/blob/test_blob_builder.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

namespace imbrt::test {
namespace {

// Reference CRC-32, bit by bit (deliberately not core's table version).
std::uint32_t crc32_bitwise(const std::uint8_t* p, std::size_t n) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return ~c;
}

struct Writer {
  Bytes& b;
  void u8(unsigned v) { b.push_back(static_cast<std::uint8_t>(v)); }
  void u16(unsigned v) { u8(v & 0xFF), u8((v >> 8) & 0xFF); }
  void u32(std::uint32_t v) { u16(v & 0xFFFF), u16(v >> 16); }
  void f32(float v) { u32(std::bit_cast<std::uint32_t>(v)); }
  void text(const std::string& s, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) u8(i < s.size() ? static_cast<unsigned char>(s[i]) : 0);
  }
};

void put_u32(Bytes& b, std::size_t at, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) b[at + k] = static_cast<std::uint8_t>(v >> (8 * k));
}

// v2 layout, written out here independently of core/blob/format.hpp.
std::size_t pad8(std::size_t bytes, int version) { return version >= 2 ? (bytes + 7) / 8 * 8 : bytes; }
int row_stride(int in, bool fixed, int version) { return version >= 2 && fixed ? (in + 3) / 4 * 4 : in; }

std::size_t record_size(const TestNetwork& n, bool fixed, int version) {
  std::size_t s = 16 + 8 * n.layers.size() + 2 * pad8(4 * n.input_dim(), version) + 2 * pad8(4 * n.output_dim(), version);
  for (const auto& l : n.layers)
    s += pad8(static_cast<std::size_t>(row_stride(l.in, fixed, version)) * l.out * (fixed ? 2 : 4), version) +
         pad8(4 * l.out, version);
  return s;
}

double activate(Activation a, double v) {
  if (a == Activation::relu) return v > 0 ? v : 0;
  if (a == Activation::tanh) return std::tanh(v);
  return v;
}

int frac_bits_for(double max_abs) {
  int f = 15;
  while (f > 0 && max_abs * std::ldexp(1.0, f) > 32767.0) --f;
  return f;
}

}  // namespace

Bytes encode(const TestBlob& blob) {
  const bool fixed = blob.number_type == NumberType::fixed16;
  Bytes b;
  Writer w{b};
  w.text("IMBR", 4);
  const int v = blob.format_version;
  auto pad = [&] { while (v >= 2 && b.size() % 8 != 0) w.u8(0); };
  w.u16(static_cast<unsigned>(v)), w.u16(32), w.u32(0);
  w.u8(static_cast<unsigned>(blob.number_type)), w.u8(static_cast<unsigned>(blob.networks.size())), w.u16(0);
  const std::size_t bound_block = (4 * blob.ve_bound.size() + 15) / 16 * 16;  // padded to 16 bytes
  w.u32(static_cast<std::uint32_t>(128 + bound_block)), w.u32(0), w.u32(0), w.u32(0);
  w.text(blob.plant_id, 16);
  w.u32(blob.control_period_us), w.u16(blob.bridge_horizon_steps);
  w.u16(static_cast<std::uint16_t>(blob.ve_bound.size()));
  w.f32(blob.action_scale), w.u32(0);
  w.text(blob.provenance, 96);
  for (float v : blob.ve_bound) w.f32(v);
  for (std::size_t i = 4 * blob.ve_bound.size(); i < bound_block; ++i) w.u8(0);
  for (const auto& n : blob.networks) {
    w.u8(static_cast<unsigned>(n.role)), w.u8(static_cast<unsigned>(n.layers.size()));
    w.u8(n.residual ? 1 : 0), w.u8(static_cast<std::uint8_t>(static_cast<std::int8_t>(n.input_frac_bits)));
    w.u16(n.input_dim()), w.u16(n.output_dim());
    w.u32(static_cast<std::uint32_t>(record_size(n, fixed, v))), w.u32(0);
    for (const auto& l : n.layers) {
      w.u16(l.in), w.u16(l.out), w.u8(static_cast<unsigned>(l.activation));
      w.u8(static_cast<std::uint8_t>(static_cast<std::int8_t>(l.weight_frac_bits)));
      w.u8(static_cast<std::uint8_t>(static_cast<std::int8_t>(l.output_frac_bits))), w.u8(0);
    }
    for (const auto* vec : {&n.input_offset, &n.input_scale, &n.output_scale, &n.output_offset}) {
      for (float x : *vec) w.f32(x);
      pad();
    }
    for (const auto& l : n.layers) {
      if (fixed) {
        const int stride = row_stride(l.in, fixed, v);
        for (int o = 0; o < l.out; ++o)
          for (int i = 0; i < stride; ++i)
            w.u16(i < l.in ? static_cast<std::uint16_t>(l.weight_q[static_cast<std::size_t>(o) * l.in + i]) : 0u);
        pad();
        for (auto x : l.bias_q) w.u32(static_cast<std::uint32_t>(x));
      } else {
        for (float x : l.weight) w.f32(x);
        pad();
        for (float x : l.bias) w.f32(x);
      }
      pad();
    }
  }
  w.u32(0);  // CRC placeholder
  put_u32(b, 8, static_cast<std::uint32_t>(b.size()));
  reseal(b);
  return b;
}

void reseal(Bytes& b) { put_u32(b, b.size() - 4, crc32_bitwise(b.data(), b.size() - 4)); }

std::span<const std::byte> as_span(const Bytes& b) { return std::as_bytes(std::span<const std::uint8_t>(b)); }

std::size_t record_offset(const TestBlob& blob, int index) {
  std::size_t at = 160 + (4 * blob.ve_bound.size() + 15) / 16 * 16;
  for (int i = 0; i < index; ++i)
    at += record_size(blob.networks[i], blob.number_type == NumberType::fixed16, blob.format_version);
  return at;
}

TestNetwork random_network(Role role, int input_dim, const std::vector<LayerShape>& shapes, bool residual,
                           std::mt19937_64& rng) {
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  TestNetwork n;
  n.role = role;
  n.residual = residual;
  int in = input_dim;
  for (const auto& s : shapes) {
    TestLayer l;
    l.in = in, l.out = s.out, l.activation = s.activation;
    const float limit = std::sqrt(6.0f / static_cast<float>(in));
    for (int k = 0; k < in * s.out; ++k) l.weight.push_back(limit * unit(rng));
    for (int k = 0; k < s.out; ++k) l.bias.push_back(0.1f * unit(rng));
    n.layers.push_back(l);
    in = s.out;
  }
  for (int i = 0; i < input_dim; ++i) {
    const float half_range = 0.5f + 2.0f * (unit(rng) + 1.0f);  // 0.5 .. 4.5 physical units
    n.input_offset.push_back(0.3f * unit(rng));
    n.input_scale.push_back(1.0f / half_range);
  }
  for (int j = 0; j < n.output_dim(); ++j) {
    n.output_scale.push_back(residual ? 0.05f * (1.5f + unit(rng)) : 1.0f + 0.5f * unit(rng));
    n.output_offset.push_back(residual ? 0.0f : 0.2f * unit(rng));
  }
  return n;
}

std::vector<float> random_physical_input(const TestNetwork& n, std::mt19937_64& rng) {
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  std::vector<float> x(n.input_dim());
  for (int i = 0; i < n.input_dim(); ++i) x[i] = n.input_offset[i] + unit(rng) / n.input_scale[i];
  return x;
}

std::vector<std::vector<double>> reference_trace(const TestNetwork& n, const std::vector<float>& p) {
  std::vector<std::vector<double>> trace;
  std::vector<double> x(n.input_dim());
  for (int i = 0; i < n.input_dim(); ++i)
    x[i] = (double{p[i]} - n.input_offset[i]) * double{n.input_scale[i]};
  trace.push_back(x);
  for (const auto& l : n.layers) {
    std::vector<double> y(l.out);
    for (int o = 0; o < l.out; ++o) {
      double acc = l.bias[o];
      for (int i = 0; i < l.in; ++i) acc += double{l.weight[o * l.in + i]} * x[i];
      y[o] = activate(l.activation, acc);
    }
    trace.push_back(y);
    x = y;
  }
  return trace;
}

std::vector<double> reference_forward(const TestNetwork& n, const std::vector<float>& p) {
  std::vector<double> y = reference_trace(n, p).back();
  for (int j = 0; j < n.output_dim(); ++j) {
    y[j] = y[j] * n.output_scale[j] + n.output_offset[j];
    if (n.residual) y[j] += p[j];
  }
  return y;
}

TestNetwork quantize(const TestNetwork& net, const std::vector<std::vector<float>>& calibration) {
  // Largest magnitude each tensor reaches on the calibration set, with 25 %
  // margin for unseen inputs.
  std::vector<double> max_abs(net.layers.size() + 1, 0.0);
  for (const auto& p : calibration) {
    auto trace = reference_trace(net, p);
    for (std::size_t t = 0; t < trace.size(); ++t)
      for (double v : trace[t]) max_abs[t] = std::max(max_abs[t], std::abs(v));
  }
  TestNetwork q = net;
  q.input_frac_bits = frac_bits_for(1.25 * max_abs[0]);
  int in_frac = q.input_frac_bits;
  for (std::size_t k = 0; k < q.layers.size(); ++k) {
    TestLayer& l = q.layers[k];
    double wmax = 0;
    for (float v : l.weight) wmax = std::max(wmax, double{std::abs(v)});
    int wf = frac_bits_for(wmax);
    for (;; --wf) {  // the loader's overflow rule: |b| + sum|w|·32767 < 2^31
      bool ok = true;
      for (int o = 0; o < l.out && ok; ++o) {
        double worst = std::abs(std::round(l.bias[o] * std::ldexp(1.0, in_frac + wf)));
        for (int i = 0; i < l.in; ++i) worst += std::abs(std::round(l.weight[o * l.in + i] * std::ldexp(1.0, wf))) * 32767;
        ok = worst < 2147483648.0;
      }
      if (ok || wf == 0) break;
    }
    l.weight_frac_bits = wf;
    l.output_frac_bits = l.activation == Activation::tanh ? 15 : frac_bits_for(1.25 * max_abs[k + 1]);
    l.weight_q.clear(), l.bias_q.clear();
    for (float v : l.weight) l.weight_q.push_back(static_cast<std::int16_t>(std::lround(v * std::ldexp(1.0, wf))));
    for (float v : l.bias) l.bias_q.push_back(static_cast<std::int32_t>(std::lround(v * std::ldexp(1.0, in_frac + wf))));
    in_frac = l.output_frac_bits;
  }
  return q;
}

TestBlob cartpole_float_blob(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  TestBlob b;
  b.networks.push_back(random_network(
      Role::actor, 4, {{64, Activation::relu}, {64, Activation::relu}, {1, Activation::tanh}}, false, rng));
  b.networks.back().output_scale = {1.0f};  // action in [-1, 1]
  b.networks.back().output_offset = {0.0f};
  b.networks.push_back(random_network(
      Role::ve, 5, {{64, Activation::relu}, {64, Activation::relu}, {4, Activation::identity}}, true, rng));
  b.networks.push_back(random_network(Role::fallback, 4, {{1, Activation::identity}}, false, rng));
  return b;
}

TestBlob cartpole_fixed_blob(std::uint64_t seed) {
  TestBlob b = cartpole_float_blob(seed);
  b.number_type = NumberType::fixed16;
  std::mt19937_64 rng(seed ^ 0x5eedu);
  for (auto& n : b.networks) {
    std::vector<std::vector<float>> calibration;
    for (int k = 0; k < 2000; ++k) calibration.push_back(random_physical_input(n, rng));
    n = quantize(n, calibration);
  }
  return b;
}

}  // namespace imbrt::test
