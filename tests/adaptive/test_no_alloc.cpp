// step() must not allocate: count global operator new and (outside sanitizer builds) malloc.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "thesis_harness.hpp"

// GCC flags malloc/free inside replaced operator new/delete as "mismatched"; that pairing is the point.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_news{0};
std::atomic<long> g_mallocs{0};
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_news.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

#if !defined(__SANITIZE_ADDRESS__)
#define TALUS_COUNT_MALLOC 1
// Eigen's heap path uses malloc directly; interpose it (glibc exports __libc_malloc).
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void* malloc(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t a, std::size_t b) {
  if (g_counting.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(a, b);
}
extern "C" void* realloc(void* p, std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
#endif

using namespace talus::adaptive;
using namespace talus::adaptive::harness;

TEST(NoAlloc, StepDoesNotAllocateForQ123) {
  for (int q = 1; q <= kMaxQ; ++q) {
    AdaptiveLawParams prm = recommended_params(q);
    prm.gains.theta_bound_relative = 0.5;  // the robust update's projection and anti-windup paths too
    prm.gains.freeze_on_saturation = true;
    AdaptiveBacksteppingLaw law(prm);  // design may allocate
    PlantState x{};
    const PlantModel pm;
    const double dt = law.params().dt_s;
    // precompute references so only step() runs inside the counted window
    std::vector<HeelReference> refs(2000);
    for (std::size_t i = 0; i < refs.size(); ++i) refs[i] = thesis_reference(i * dt, 1.0);
    std::vector<double> forces(refs.size());
    g_news = 0;
    g_mallocs = 0;
    g_counting = true;
    for (std::size_t i = 0; i < refs.size(); ++i) {
      const AdaptiveLawOutput o = law.step(SeaMeasurement{x.z1, x.v1, x.z2, x.v2}, refs[i], i % 3 == 0);
      forces[i] = o.force_n;
      // cheap Euler plant inside the window (no allocation there either)
      const double spring = pm.k_npm * (x.z1 - x.z2);
      x.v1 += dt * (-pm.g_mps2 + (o.force_n - spring) / pm.m1_kg);
      x.v2 += dt * (-pm.g_mps2 + spring / pm.m2_kg);
      x.z1 += dt * x.v1;
      x.z2 += dt * x.v2;
    }
    law.step(SeaMeasurement{std::nan(""), 0, 0, 0}, refs[0]);  // the fault path too
    g_counting = false;
    EXPECT_EQ(g_news.load(), 0) << "q=" << q;
    EXPECT_EQ(g_mallocs.load(), 0) << "q=" << q;
    EXPECT_TRUE(std::isfinite(forces.back()));
  }
#if TALUS_COUNT_MALLOC
  // the counter itself works
  g_counting = true;
  void* p = std::malloc(64);
  g_counting = false;
  std::free(p);
  EXPECT_GE(g_mallocs.load(), 1);
#endif
}
