// Zero heap use: counts every global allocation while blobs are parsed and
// loaded and while 10,000 forward passes run, float and fixed point.
// Under ASan (IMBRT_SANITIZED) the sanitizer owns the allocator, so the
// counter (allocation_counter.cpp) is compiled out and the tests skip, saying so.
#include <gtest/gtest.h>

#include <cstdlib>
#include <new>
#include <vector>

#include "core/blob/blob_reader.hpp"
#include "core/blob/load_network.hpp"
#include "core/plants/cartpole/profile.hpp"
#include "tests/core/allocation_counter.hpp"
#include "tests/core/blob/test_blob_builder.hpp"

namespace imbrt {
namespace {

using test::allocations;

// Keeps the compiler from eliding a malloc/free pair it can see through.
void* escape(void* p) {
  asm volatile("" : : "g"(p) : "memory");
  return p;
}

TEST(NoHeap, CounterSeesAnAllocation) {
  IMBRT_SKIP_WITHOUT_ALLOCATION_COUNTER();
  const long before = allocations();
  auto* v = new std::vector<int>(100);  // proves the counter works, so the next tests can fail
  EXPECT_GE(allocations() - before, 2);
  delete v;
}

// Eigen's aligned allocator and C code allocate without operator new: each
// entry point must be counted, or a forward pass could allocate unseen.
TEST(NoHeap, CounterSeesEveryCAllocationFunction) {
  IMBRT_SKIP_WITHOUT_ALLOCATION_COUNTER();
  long before = allocations();
  void* m = escape(std::malloc(24));
  EXPECT_EQ(allocations() - before, 1) << "malloc";
  before = allocations();
  void* c = escape(std::calloc(3, 8));
  EXPECT_EQ(allocations() - before, 1) << "calloc";
  before = allocations();
  m = escape(std::realloc(m, 4096));
  EXPECT_EQ(allocations() - before, 1) << "realloc";
  before = allocations();
  void* a = escape(std::aligned_alloc(64, 128));
  EXPECT_EQ(allocations() - before, 1) << "aligned_alloc";
  before = allocations();
  void* pm = nullptr;
  ASSERT_EQ(posix_memalign(&pm, 64, 128), 0);
  escape(pm);
  EXPECT_EQ(allocations() - before, 1) << "posix_memalign";
  before = allocations();
  auto* aligned_new = new (std::align_val_t{64}) float[16];
  escape(aligned_new);
  EXPECT_GE(allocations() - before, 1) << "aligned operator new";
  ::operator delete[](aligned_new, std::align_val_t{64});
  for (void* p : {m, c, a, pm}) std::free(p);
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
  IMBRT_SKIP_WITHOUT_ALLOCATION_COUNTER();
  const auto bytes = test::encode(test::cartpole_float_blob(1));  // the builder itself may allocate
  parse_load_and_run_without_heap<float>(bytes);
}

TEST(NoHeap, FixedParseLoadAndTenThousandForwardPasses) {
  IMBRT_SKIP_WITHOUT_ALLOCATION_COUNTER();
  const auto bytes = test::encode(test::cartpole_fixed_blob(1));
  parse_load_and_run_without_heap<Fixed16>(bytes);
}

TEST(NoHeap, FixedIntegerPathWithoutHeap) {
  IMBRT_SKIP_WITHOUT_ALLOCATION_COUNTER();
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
