// Reference points for "fraction of peak": the single-core FP32 FMA
// throughput (12 independent 512-bit or 256-bit FMA chains, enough to cover
// latency × pipes) and the core clock (a chain of dependent 1-cycle adds).
#include <benchmark/benchmark.h>

#include <immintrin.h>

namespace {

#if defined(__AVX512F__)
using Vec = __m512;
inline Vec splat(float v) { return _mm512_set1_ps(v); }
inline Vec fma(Vec a, Vec b, Vec c) { return _mm512_fmadd_ps(a, b, c); }
constexpr int kLanes = 16;
#elif defined(__FMA__)
using Vec = __m256;
inline Vec splat(float v) { return _mm256_set1_ps(v); }
inline Vec fma(Vec a, Vec b, Vec c) { return _mm256_fmadd_ps(a, b, c); }
constexpr int kLanes = 8;
#endif

#if defined(__AVX512F__) || defined(__FMA__)
void BM_PeakFma(benchmark::State& state) {
  constexpr int kInner = 1000;
  Vec a0 = splat(1.0f), a1 = splat(1.1f), a2 = splat(1.2f), a3 = splat(1.3f), a4 = splat(1.4f), a5 = splat(1.5f);
  Vec a6 = splat(1.6f), a7 = splat(1.7f), a8 = splat(1.8f), a9 = splat(1.9f), a10 = splat(2.0f), a11 = splat(2.1f);
  const Vec m = splat(0.999999f), c = splat(1e-7f);
  for (auto _ : state) {
    for (int i = 0; i < kInner; ++i) {
      a0 = fma(a0, m, c), a1 = fma(a1, m, c), a2 = fma(a2, m, c), a3 = fma(a3, m, c);
      a4 = fma(a4, m, c), a5 = fma(a5, m, c), a6 = fma(a6, m, c), a7 = fma(a7, m, c);
      a8 = fma(a8, m, c), a9 = fma(a9, m, c), a10 = fma(a10, m, c), a11 = fma(a11, m, c);
      asm volatile("" : "+x"(a0), "+x"(a1), "+x"(a2), "+x"(a3), "+x"(a4), "+x"(a5), "+x"(a6), "+x"(a7), "+x"(a8),
                   "+x"(a9), "+x"(a10), "+x"(a11));
    }
  }
  benchmark::DoNotOptimize(a0);
  state.counters["FLOP/s"] =
      benchmark::Counter(2.0 * kLanes * 12 * kInner, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_PeakFma)->Name("peak/fp32_fma");
#endif

void BM_CoreClock(benchmark::State& state) {
  constexpr int kInner = 1000;
  unsigned long x = 0;
  for (auto _ : state) {
    for (int i = 0; i < kInner; ++i)
      asm volatile("add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\t"
                   "add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0"
                   : "+r"(x));
  }
  benchmark::DoNotOptimize(x);
  // One dependent add per cycle: this counter is the clock in Hz.
  state.counters["cycles/s"] = benchmark::Counter(10.0 * kInner, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_CoreClock)->Name("peak/core_clock");

}  // namespace
