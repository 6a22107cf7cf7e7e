// step() must not allocate: count global operator new and (outside sanitizer builds) malloc
// (tests/support/alloc_counter.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "alloc_counter.hpp"
#include "thesis_harness.hpp"

using namespace talus::adaptive;
using namespace talus::adaptive::harness;

TEST(NoAlloc, StepDoesNotAllocateForQ123) {
  for (int run = 0; run < 2 * kMaxQ; ++run) {
    const int q = run / 2 + 1;
    const bool strike_phase = run % 2 == 1;  // the phase model's phase: wrapped, or locked to the strikes
    AdaptiveLawParams prm = recommended_params(q);
    prm.gains.theta_bound_relative = 0.5;  // the robust update's projection and anti-windup paths too
    prm.gains.freeze_on_saturation = true;
    // The phase model with its per-stride learning (complex solve for H(j w_j)): strides of 5 ms here.
    prm.phase_model.harmonics = kMaxPhaseHarmonics;
    prm.phase_model.max_saturated_fraction = 1.0;
    prm.phase_model.strike_phase = strike_phase;
    prm.phase_model.period_smoothing = 0.3;
    prm.blend_time_s = 0.0;
    const double stride_s = 0.005;
    AdaptiveBacksteppingLaw law(prm);  // design may allocate
    PlantState x{};
    const PlantModel pm;
    const double dt = law.params().dt_s;
    // precompute references so only step() runs inside the counted window
    std::vector<HeelReference> refs(2000);
    for (std::size_t i = 0; i < refs.size(); ++i) refs[i] = thesis_reference(i * dt, 1.0);
    std::vector<double> forces(refs.size());
    talus::test::alloc_count_begin();
    for (std::size_t i = 0; i < refs.size(); ++i) {
      const double t = static_cast<double>(i) * dt;
      const AdaptiveLawOutput o = law.step(SeaMeasurement{x.z1, x.v1, x.z2, x.v2}, refs[i], i % 3 == 0,
                                           GaitPhase{t / stride_s - std::floor(t / stride_s), stride_s,
                                                     strike_phase ? static_cast<std::int64_t>(t / stride_s) + 1 : -1});
      forces[i] = o.force_n;
      // cheap Euler plant inside the window (no allocation there either)
      const double spring = pm.k_npm * (x.z1 - x.z2);
      x.v1 += dt * (-pm.g_mps2 + (o.force_n - spring) / pm.m1_kg);
      x.v2 += dt * (-pm.g_mps2 + spring / pm.m2_kg);
      x.z1 += dt * x.v1;
      x.z2 += dt * x.v2;
    }
    law.step(SeaMeasurement{std::nan(""), 0, 0, 0}, refs[0]);  // the fault path too
    const talus::test::AllocCounts n = talus::test::alloc_counts_end();
    EXPECT_EQ(n.news, 0u) << "q=" << q << " strike_phase " << strike_phase;
    EXPECT_EQ(n.mallocs, 0u) << "q=" << q << " strike_phase " << strike_phase;
    EXPECT_TRUE(std::isfinite(forces.back()));
    EXPECT_GE(law.phase_model_updates(), 2u)
        << "q=" << q << " strike_phase " << strike_phase;  // the learning ran inside the window
  }
  if (talus::test::counts_malloc()) {  // the counter itself works
    talus::test::alloc_count_begin();
    void* volatile p = std::malloc(64);  // volatile: a malloc/free pair may be elided otherwise
    const talus::test::AllocCounts n = talus::test::alloc_counts_end();
    std::free(p);
    EXPECT_GE(n.mallocs, 1u);
  }
}
