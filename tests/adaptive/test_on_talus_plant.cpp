// Cross-check: the adaptive law on the project's plant library (talus_plant, thesis preset =
// eq. 4.1-4.2, force input) gives the same closed loop as the harness' own RK4 plant.
#include <gtest/gtest.h>

#include "talus/sim/sea_plant.hpp"
#include "thesis_harness.hpp"

using namespace talus::adaptive;
using namespace talus::adaptive::harness;

TEST(OnTalusPlant, RecommendedLawMatchesHarnessPlant) {
  const AdaptiveLawParams p = recommended_params(1);
  AdaptiveBacksteppingLaw law_ref(p);
  const Metrics ref = run_closed_loop(law_ref, Scenario{});
  ASSERT_FALSE(ref.faulted);

  AdaptiveBacksteppingLaw law(p);
  talus::sim::SeaPlant plant(talus::sim::sea_thesis_preset().plant, talus::sim::SeaState{});
  const double dt = p.dt_s;
  const long n = std::lround(3.0 / dt), n_last = std::lround(1.0 / dt);
  double e_inf_last = 0, se = 0, sde = 0, sd = 0, fmax = 0;
  for (long i = 0; i < n; ++i) {
    const double t = i * dt;
    const auto& s = plant.state();
    const HeelReference r = thesis_reference(t, 1.0);
    const AdaptiveLawOutput o = law.step(SeaMeasurement{s.x1_m, s.v1_mps, s.x2_m, s.v2_mps}, r);
    ASSERT_FALSE(o.fault) << to_string(o.reason) << " at t=" << t;
    const double d = thesis_disturbance_n(t, 1.0, 80.0);
    fmax = std::max(fmax, std::abs(o.force_n));
    if (i >= n - n_last) {
      const double e = s.x2_m - r.z_m;
      e_inf_last = std::max(e_inf_last, std::abs(e));
      se += e * e;
      sde += (o.d_hat_n - d) * (o.d_hat_n - d);
      sd += d * d;
    }
    plant.step(talus::sim::SeaInput{o.force_n, 0.0, d}, dt);
  }
  const double e_rms = std::sqrt(se / n_last);
  EXPECT_NEAR(e_rms, ref.e_rms_last_m, 0.1 * ref.e_rms_last_m);
  EXPECT_NEAR(e_inf_last, ref.e_inf_last_m, 0.1 * ref.e_inf_last_m);
  EXPECT_LT(std::sqrt(sde / n_last), 0.02 * std::sqrt(sd / n_last));
  EXPECT_LT(fmax, 1.5e3);
}
