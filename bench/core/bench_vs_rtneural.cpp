// Batch-1 latency of an actor (4-64-64-1, tanh out) and a VE (5-64-64-4, residual):
// imbrt (float, Fixed16) against an RTNeural-style Eigen fixed-size model
// (bench/core/eigen_mlp_standin.hpp, always built) and, when the build points
// IMBRT_RTNEURAL_DIR at a checkout of RTNeural, against RTNeural's own
// ModelT. One binary, the same compiler flags, the same weights; contenders
// take turns within each round (the order rotates), so a noisy neighbour
// slows all of them alike. Each forward pass's input depends on the previous
// output (latency, not throughput), cycling through 64 states.
//
//   bench_vs_rtneural [ROUNDS]   -> CSV on stdout: metric,value,unit
// (scripts/bench.sh adds the preset, commit and CPU; bench/results/vs-rtneural.md).
// speedup_vs_X is the median over rounds of X's time / the contender's time
// in the same round.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <time.h>

#include "bench/core/eigen_mlp_standin.hpp"
#include "bench/core/random_model.hpp"
#include "core/nn/dense.hpp"
#include "core/nn/mlp.hpp"
#if defined(IMBRT_WITH_RTNEURAL)
// RTNeural's CMake sets 32 with AVX (cmake/SIMDExtensions.cmake).
#define RTNEURAL_DEFAULT_ALIGNMENT 32
#include <RTNeural/RTNeural.h>
#endif

namespace {

using namespace imbrt;
using bench::StandinAct;
using bench::StandinDense;
using bench::StandinModel;

constexpr int kStates = 64;

// imbrt's float layer without skipping the zero inputs of its matrix-vector
// layers: its cost when every ReLU is active (the worst case, same result).
template <int In, int Out, Activation Act>
struct DenseEveryTerm : DenseF32<In, Out, Act> {
  using Base = DenseF32<In, Out, Act>;
  void forward(const typename Base::InVec& x, typename Base::OutVec& y) const {
    if constexpr (packet::kSupported<In, Out>) {
      packet::dense_colmajor<In, Out, false>(this->weight.data(), this->bias.data(), x.data(), y.data());
      Base::activate(y);
    } else {
      Base::forward(x, y);
    }
  }
};
template <class S, int In, int Out, Activation Act>
using EveryTermLayer = DenseEveryTerm<In, Out, Act>;

// The shapes of issue 26's comparison (those the product compiles for its
// first plant), by number type S and layer kind L.
template <class S, template <class, int, int, Activation> class L = DenseT>
using Actor = MlpT<S, L<S, 4, 64, Activation::relu>, L<S, 64, 64, Activation::relu>, L<S, 64, 1, Activation::tanh>>;
template <class S, template <class, int, int, Activation> class L = DenseT>
using Ve = ResidualMlpT<S, L<S, 5, 64, Activation::relu>, L<S, 64, 64, Activation::relu>,
                        L<S, 64, 4, Activation::identity>>;

template <int N>
std::array<std::array<float, N>, kStates> random_states(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::array<std::array<float, N>, kStates> s{};
  for (auto& row : s)
    for (auto& v : row) v = u(rng);
  return s;
}

// One contender: runs `n` dependent forward passes, returns the last output's
// first element (kept alive by the caller).
struct Contender {
  std::string network, name;
  std::function<float(long)> run;
  std::vector<double> ns;  // per round
};

// The weights of a float imbrt layer, copied into an RTNeural-style layer.
template <class Dst, class Src>
void copy_to_standin(Dst& dst, const Src& src) {
  for (int o = 0; o < Src::kOut; ++o) {
    for (int i = 0; i < Src::kIn; ++i) dst.weights(o, i) = src.weight(o, i);
    dst.weights(o, Src::kIn) = src.bias[o];
  }
}

#if defined(IMBRT_WITH_RTNEURAL)
template <class Dst, class Src>
void copy_to_rtneural(Dst& dst, const Src& src) {
  std::vector<std::vector<float>> w(Src::kOut, std::vector<float>(Src::kIn));
  std::vector<float> b(Src::kOut);
  for (int o = 0; o < Src::kOut; ++o) {
    for (int i = 0; i < Src::kIn; ++i) w[o][i] = src.weight(o, i);
    b[o] = src.bias[o];
  }
  dst.setWeights(w);
  dst.setBias(b.data());
}
#endif

// A timed loop over the states; `forward(in)` returns the first output, fed
// back into the next input so consecutive passes cannot overlap.
template <std::size_t In, class Forward>
std::function<float(long)> loop(const std::array<std::array<float, In>, kStates>& states, Forward forward) {
  return [&states, forward](long n) mutable {
    float carry = 0.0f;
    for (long k = 0; k < n; ++k) {
      alignas(64) std::array<float, In> in = states[k & (kStates - 1)];  // RTNeural reads it aligned
      in[0] += 0.0f * carry;  // not foldable without -ffast-math: a true dependency
      carry = forward(in);
    }
    return carry;
  };
}

void fail(const char* what) {
  std::fprintf(stderr, "bench_vs_rtneural: error: %s\n", what);
  std::exit(1);
}

double thread_cpu_ns() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e9 * static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const int rounds = argc > 1 ? std::atoi(argv[1]) : 101;
  if (rounds < 1 || argc > 2) fail("usage: bench_vs_rtneural [ROUNDS >= 1]");

  static Actor<float> actor;
  static Ve<float> ve;
  static Actor<float, EveryTermLayer> actor_dense;
  static Ve<float, EveryTermLayer> ve_dense;
  bench::randomise(actor_dense, 7);
  bench::randomise(ve_dense, 8);
  static Actor<Fixed16> actor_q;
  static Ve<Fixed16> ve_q;
  bench::randomise(actor, 7);
  bench::randomise(ve, 8);
  bench::randomise(actor_q, 7);
  bench::randomise(ve_q, 8);
  static const auto actor_states = random_states<4>(1);
  static const auto ve_states = random_states<5>(2);

  using Relu = StandinAct;
  static StandinModel<StandinDense<4, 64, Relu::relu>, StandinDense<64, 64, Relu::relu>, StandinDense<64, 1, Relu::tanh>>
      actor_standin;
  static StandinModel<StandinDense<5, 64, Relu::relu>, StandinDense<64, 64, Relu::relu>, StandinDense<64, 4, Relu::identity>>
      ve_standin;
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (copy_to_standin(std::get<I>(actor_standin.layers), std::get<I>(actor.layers)), ...);
    (copy_to_standin(std::get<I>(ve_standin.layers), std::get<I>(ve.layers)), ...);
  }(std::make_index_sequence<3>{});

  std::vector<Contender> all;
  all.push_back({"actor", "imbrt_float", loop(actor_states, [](const std::array<float, 4>& in) {
                   std::array<float, 1> out;
                   actor.forward(in, out);
                   return out[0];
                 }), {}});
  all.push_back({"actor", "imbrt_float_every_term", loop(actor_states, [](const std::array<float, 4>& in) {
                   std::array<float, 1> out;
                   actor_dense.forward(in, out);
                   return out[0];
                 }), {}});
  all.push_back({"actor", "imbrt_fixed16", loop(actor_states, [](const std::array<float, 4>& in) {
                   std::array<float, 1> out;
                   actor_q.forward(in, out);
                   return out[0];
                 }), {}});
  all.push_back({"actor", "eigen_standin", loop(actor_states, [](const std::array<float, 4>& in) {
                   return actor_standin.forward(in)(0);
                 }), {}});
  // The VE is residual (imbrt adds the input back); the others return the
  // network's output only, so imbrt does slightly more work.
  all.push_back({"ve", "imbrt_float", loop(ve_states, [](const std::array<float, 5>& in) {
                   std::array<float, 4> out;
                   ve.forward(in, out);
                   return out[0];
                 }), {}});
  all.push_back({"ve", "imbrt_float_every_term", loop(ve_states, [](const std::array<float, 5>& in) {
                   std::array<float, 4> out;
                   ve_dense.forward(in, out);
                   return out[0];
                 }), {}});
  all.push_back({"ve", "imbrt_fixed16", loop(ve_states, [](const std::array<float, 5>& in) {
                   std::array<float, 4> out;
                   ve_q.forward(in, out);
                   return out[0];
                 }), {}});
  all.push_back({"ve", "eigen_standin", loop(ve_states, [](const std::array<float, 5>& in) {
                   return ve_standin.forward(in)(0);
                 }), {}});
  std::string reference = "eigen_standin";
#if defined(IMBRT_WITH_RTNEURAL)
  namespace rt = RTNeural;
  static rt::ModelT<float, 4, 1, rt::DenseT<float, 4, 64>, rt::ReLuActivationT<float, 64>, rt::DenseT<float, 64, 64>,
                    rt::ReLuActivationT<float, 64>, rt::DenseT<float, 64, 1>, rt::TanhActivationT<float, 1>>
      actor_rt;
  static rt::ModelT<float, 5, 4, rt::DenseT<float, 5, 64>, rt::ReLuActivationT<float, 64>, rt::DenseT<float, 64, 64>,
                    rt::ReLuActivationT<float, 64>, rt::DenseT<float, 64, 4>>
      ve_rt;
  copy_to_rtneural(actor_rt.template get<0>(), std::get<0>(actor.layers));
  copy_to_rtneural(actor_rt.template get<2>(), std::get<1>(actor.layers));
  copy_to_rtneural(actor_rt.template get<4>(), std::get<2>(actor.layers));
  copy_to_rtneural(ve_rt.template get<0>(), std::get<0>(ve.layers));
  copy_to_rtneural(ve_rt.template get<2>(), std::get<1>(ve.layers));
  copy_to_rtneural(ve_rt.template get<4>(), std::get<2>(ve.layers));
  all.push_back({"actor", "rtneural", loop(actor_states, [](const std::array<float, 4>& in) {
                   return actor_rt.forward(in.data());
                 }), {}});
  all.push_back({"ve", "rtneural", loop(ve_states, [](const std::array<float, 5>& in) {
                   return ve_rt.forward(in.data());
                 }), {}});
  reference = "rtneural";
#endif

  // Same weights, same answers (the VE's residual taken off): a wrong copy
  // would make the timings meaningless.
  for (const auto& row : actor_states) {
    alignas(64) const std::array<float, 4> s = row;
    std::array<float, 1> a;
    actor.forward(s, a);
    std::array<float, 1> every;
    actor_dense.forward(s, every);
    if (every != a) fail("actor: skipping zero inputs changed a result");
    if (std::fabs(a[0] - actor_standin.forward(s)(0)) > 1e-4f) fail("actor: stand-in disagrees with imbrt");
#if defined(IMBRT_WITH_RTNEURAL)
    if (std::fabs(a[0] - actor_rt.forward(s.data())) > 1e-4f) fail("actor: RTNeural disagrees with imbrt");
#endif
  }
  for (const auto& row : ve_states) {
    alignas(64) const std::array<float, 5> s = row;
    std::array<float, 4> v;
    ve.forward(s, v);
    std::array<float, 4> every;
    ve_dense.forward(s, every);
    if (every != v) fail("ve: skipping zero inputs changed a result");
    for (int j = 0; j < 4; ++j) {
      if (std::fabs(v[j] - s[j] - ve_standin.forward(s)(j)) > 1e-4f) fail("ve: stand-in disagrees with imbrt");
#if defined(IMBRT_WITH_RTNEURAL)
      ve_rt.forward(s.data());
      if (std::fabs(v[j] - s[j] - ve_rt.getOutputs()[j]) > 1e-4f) fail("ve: RTNeural disagrees with imbrt");
#endif
    }
  }

  // Each contender's batch lasts ~1 ms per round; the first round warms up.
  // Thread CPU time, not wall time: on a shared machine the wall clock also
  // counts the time this thread waited for a core.
  volatile float sink = 0.0f;
  constexpr long kPasses = 5000;
  for (int r = -1; r < rounds; ++r) {
    for (std::size_t k = 0; k < all.size(); ++k) {
      auto& c = all[(k + static_cast<std::size_t>(r + 1)) % all.size()];
      const double t0 = thread_cpu_ns();
      sink = sink + c.run(kPasses);
      const double t1 = thread_cpu_ns();
      if (r >= 0) c.ns.push_back((t1 - t0) / kPasses);
    }
  }

  // Per round, reference ns / contender ns: both measured within the same
  // few milliseconds. The median of those ratios is the headline.
  std::printf("metric,value,unit\n");
  std::printf("rounds,%d,count\n", rounds);
  for (const auto& c : all) {
    const Contender* ref = nullptr;
    for (const auto& o : all)
      if (o.network == c.network && o.name == reference) ref = &o;
    std::vector<double> ratio;
    for (std::size_t r = 0; r < c.ns.size(); ++r) ratio.push_back(ref->ns[r] / c.ns[r]);
    const char* n = c.network.c_str();
    const char* name = c.name.c_str();
    std::printf("%s.%s.median_ns,%.1f,ns\n", n, name, median(c.ns));
    std::printf("%s.%s.min_ns,%.1f,ns\n", n, name, *std::min_element(c.ns.begin(), c.ns.end()));
    if (&c != ref) std::printf("%s.%s.speedup_vs_%s,%.2f,x\n", n, name, reference.c_str(), median(ratio));
  }
  return 0;
}
