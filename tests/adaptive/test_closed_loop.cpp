// Closed loop on the thesis plant (eq. 4.1-4.2) with the Appendix C reference and ground-reaction
// disturbance (Table 6.1 case 1: 80 kg, 1 s stride, three cycles).
#include <gtest/gtest.h>

#include "thesis_harness.hpp"

using namespace talus::adaptive;
using namespace talus::adaptive::harness;

TEST(ClosedLoop, RecommendedGainsTrackWithBoundedForceForQ123) {
  for (int q = 1; q <= 3; ++q) {
    AdaptiveBacksteppingLaw law(recommended_params(q));
    const Metrics m = run_closed_loop(law, Scenario{});
    ASSERT_FALSE(m.faulted) << "q=" << q << " " << to_string(m.reason);
    EXPECT_LT(m.e_inf_run_m, 1.0e-3) << "q=" << q;  // published (Table 7.1 case 1): 7 mm
    EXPECT_LT(m.e_rms_last_m, 0.2e-3) << "q=" << q;
    EXPECT_LT(m.f_max_n, 1.5e3) << "q=" << q;                    // peak of the disturbance itself is ~1 kN
    EXPECT_LT(m.f_rms_last_n, 420.0) << "q=" << q;               // ~ RMS of d (380 N)
    EXPECT_LT(m.dhat_err_rms_n, 0.02 * m.d_rms_n) << "q=" << q;  // estimate tracks d(t)
  }
}

TEST(ClosedLoop, NoStartupSpikeWithBlendButThesisStartHasOne) {
  AdaptiveLawParams p = recommended_params(1);
  {
    AdaptiveBacksteppingLaw law(p);
    const Metrics m = run_closed_loop(law, Scenario{});
    ASSERT_FALSE(m.faulted);
    EXPECT_LT(m.f_max_start_n, 400.0);  // first 50 ms
    EXPECT_LT(m.f_max_start_n, 0.5 * m.f_max_last_n);
  }
  {
    // No disturbance at start: the first force is the model-consistent one (gravity hold) and stays small.
    AdaptiveBacksteppingLaw law(p);
    Scenario sc;
    sc.cycles = 1;
    sc.disturbance = [](double t) { return t < 0.3 ? 0.0 : thesis_disturbance_n(t, 1.0, 80.0); };
    const Metrics m = run_closed_loop(law, sc);
    ASSERT_FALSE(m.faulted);
    EXPECT_LT(m.f_max_start_n, 60.0);
  }
  {
    // The thesis start (all states 0, no blend, App. C gains) asks for tens of kN.
    AdaptiveLawParams t = thesis_params(1);
    t.force_fault_n = 1e9;
    AdaptiveBacksteppingLaw law(t);
    Scenario sc;
    sc.cycles = 1;
    const Metrics m = run_closed_loop(law, sc);
    EXPECT_GT(m.f_max_start_n, 1e4);
  }
}

TEST(ClosedLoop, PublishedGainsAreHighGainFeedbackWithoutWorkingAdaptation) {
  // App. C: gamma = 1e-11 in companion coordinates changes nothing vs gamma = 0, and the estimate stays ~0.
  AdaptiveLawParams on = thesis_params(1);
  on.blend_time_s = 0.2;
  AdaptiveLawParams off = on;
  off.gains.gamma = 0.0;
  AdaptiveBacksteppingLaw law_on(on), law_off(off);
  const Metrics m_on = run_closed_loop(law_on, Scenario{});
  const Metrics m_off = run_closed_loop(law_off, Scenario{});
  ASSERT_FALSE(m_on.faulted);
  ASSERT_FALSE(m_off.faulted);
  EXPECT_NEAR(m_on.e_rms_last_m, m_off.e_rms_last_m, 1e-3 * m_off.e_rms_last_m);
  EXPECT_LT(m_on.dhat_rms_n, 0.01 * m_on.d_rms_n);
  // and its error is of the size Table 7.1 reports (7 mm max for case 1)
  EXPECT_GT(m_off.e_inf_last_m, 5e-3);
  EXPECT_LT(m_off.e_inf_last_m, 9e-3);
}

TEST(ClosedLoop, AdaptationOnBeatsOffAndPublished) {
  AdaptiveLawParams on = recommended_params(1);
  AdaptiveLawParams off = on;
  off.gains.gamma = 0.0;
  AdaptiveBacksteppingLaw law_on(on), law_off(off);
  const Metrics m_on = run_closed_loop(law_on, Scenario{});
  const Metrics m_off = run_closed_loop(law_off, Scenario{});
  ASSERT_FALSE(m_on.faulted);
  ASSERT_FALSE(m_off.faulted);
  EXPECT_EQ(m_off.dhat_rms_n, 0.0);                     // off: no estimate at all
  EXPECT_LT(m_on.dhat_err_rms_n, 0.02 * m_on.d_rms_n);  // on: the estimate follows d(t)
  EXPECT_LT(m_on.e_rms_last_m, 0.05 * m_off.e_rms_last_m);
  EXPECT_LT(m_on.e_inf_last_m, 7e-3 / 5);        // published 7 mm
  EXPECT_LT(m_on.f_max_n, 1.1 * m_off.f_max_n);  // at no extra peak force
}

TEST(ClosedLoop, ThesisTableCasesStayBounded) {
  // Table 6.1: {80, 60} kg x {1, 0.7} s, q = 1 and 2, recommended gains.
  for (int q = 1; q <= 2; ++q)
    for (double w : {80.0, 60.0})
      for (double T : {1.0, 0.7}) {
        AdaptiveBacksteppingLaw law(recommended_params(q));
        Scenario sc;
        sc.weight_kg = w;
        sc.stride_s = T;
        const Metrics m = run_closed_loop(law, sc);
        ASSERT_FALSE(m.faulted) << q << " " << w << " " << T;
        EXPECT_LT(m.e_inf_run_m, 1.5e-3) << q << " " << w << " " << T;
        EXPECT_LT(m.f_max_n, 1.5e3) << q << " " << w << " " << T;
      }
}
