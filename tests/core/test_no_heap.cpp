// Zero heap use: counts every global allocation while blobs are parsed and
// loaded and while 10,000 forward passes run, float and fixed point.
// Under ASan (IMBRT_SANITIZED) the sanitizer owns operator new, so the
// replacement is compiled out and the tests skip.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "core/blob/blob_reader.hpp"
#include "core/blob/load_network.hpp"
#include "core/models/cartpole.hpp"
#include "tests/core/test_blob_builder.hpp"

#ifndef IMBRT_SANITIZED
namespace {
std::atomic<long> g_allocations{0};
void* counted_alloc(std::size_t n, std::size_t align = alignof(std::max_align_t)) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (n == 0) n = 1;
  void* p = align > alignof(std::max_align_t) ? std::aligned_alloc(align, (n + align - 1) / align * align) : std::malloc(n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t n) { return counted_alloc(n); }
void* operator new[](std::size_t n) { return counted_alloc(n); }
void* operator new(std::size_t n, std::align_val_t a) { return counted_alloc(n, static_cast<std::size_t>(a)); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted_alloc(n, static_cast<std::size_t>(a)); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try { return counted_alloc(n); } catch (...) { return nullptr; }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  try { return counted_alloc(n); } catch (...) { return nullptr; }
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
#endif

namespace imbrt {
namespace {

#ifdef IMBRT_SANITIZED
#define SKIP_UNDER_SANITIZER() GTEST_SKIP() << "ASan owns operator new in this build"
long allocations() { return 0; }
#else
#define SKIP_UNDER_SANITIZER() (void)0
long allocations() { return g_allocations.load(); }
#endif

TEST(NoHeap, CounterSeesAnAllocation) {
  SKIP_UNDER_SANITIZER();
  const long before = allocations();
  auto* v = new std::vector<int>(100);  // proves the counter works, so the next tests can fail
  EXPECT_GE(allocations() - before, 2);
  delete v;
}

template <class S>
void parse_load_and_run_without_heap(const test::Bytes& bytes) {
  static CartpoleActor<S> actor;
  static CartpoleVe<S> ve;
  static CartpoleFallback<S> fallback;
  static BlobView view;
  const long before = allocations();
  ASSERT_EQ(parse_blob(test::as_span(bytes), view), Status::ok);
  ASSERT_EQ(load_networks(view, LoadTarget{Role::actor, actor}, LoadTarget{Role::ve, ve},
                          LoadTarget{Role::fallback, fallback}),
            Status::ok);
  std::array<float, 4> s{0.1f, -0.2f, 0.03f, 0.4f};
  std::array<float, 1> a{}, f{};
  std::array<float, 4> next{};
  float checksum = 0;
  for (int n = 0; n < 10000; ++n) {
    actor.forward(s, a);
    fallback.forward(s, f);
    ve.forward({s[0], s[1], s[2], s[3], a[0]}, next);
    for (int j = 0; j < 4; ++j) s[j] = 0.5f * next[j];  // keep inputs moving and bounded
    checksum += a[0] + f[0];
  }
  const long after = allocations();
  EXPECT_EQ(after - before, 0) << "heap allocations during parse/load/forward";
  EXPECT_TRUE(std::isfinite(checksum));
}

TEST(NoHeap, FloatParseLoadAndTenThousandForwardPasses) {
  SKIP_UNDER_SANITIZER();
  const auto bytes = test::encode(test::cartpole_float_blob(1));  // the builder itself may allocate
  parse_load_and_run_without_heap<float>(bytes);
}

TEST(NoHeap, FixedParseLoadAndTenThousandForwardPasses) {
  SKIP_UNDER_SANITIZER();
  const auto bytes = test::encode(test::cartpole_fixed_blob(1));
  parse_load_and_run_without_heap<Fixed16>(bytes);
}

TEST(NoHeap, FixedIntegerPathWithoutHeap) {
  SKIP_UNDER_SANITIZER();
  const auto bytes = test::encode(test::cartpole_fixed_blob(2));
  static BlobView view;
  static CartpoleVe<Fixed16> ve;
  const long before = allocations();
  ASSERT_EQ(parse_blob(test::as_span(bytes), view), Status::ok);
  ASSERT_EQ(load_network(view, Role::ve, ve), Status::ok);
  std::array<std::int32_t, 5> in{1000, -2000, 300, 40000, 65536};
  std::array<std::int32_t, 4> out{};
  for (int n = 0; n < 10000; ++n) {
    ve.forward_q16(in, out);
    in[n % 4] = out[n % 4] / 2;
  }
  EXPECT_EQ(allocations() - before, 0);
}

}  // namespace
}  // namespace imbrt
