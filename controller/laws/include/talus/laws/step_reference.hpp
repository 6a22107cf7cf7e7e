#pragma once
// Position step reference and step-response indicators of thesis Sec. 6.2 / Table 7.2
// (steps of 0.01, 0.02, 0.03 m; percentage overshoot; settling time = time to reach and stay
// within 5 % of the desired value).
#include "talus/laws/sea_law.hpp"

namespace talus::laws {

struct StepReferenceParams {
  double base_m = 0.0;        // heel reference before the step
  double amplitude_m = 0.01;  // 0.01 / 0.02 / 0.03 m in Table 7.2
  double step_time_s = 0.1;
};

// Pure step: derivatives are zero (the experiment applies a position step).
HeelReference step_reference(const StepReferenceParams& p, double t_s) noexcept;

struct StepMetricsState {
  double peak_excursion_m = 0.0;  // max of (y - base) * sign(amplitude) after the step
  double last_outside_s = 0.0;    // last time |y - target| > band
  bool seen_after_step = false;
};

struct StepMetrics {
  double overshoot_pct = 0.0;    // (peak - amplitude) / amplitude * 100, >= 0
  double settling_time_s = 0.0;  // from the step to the last exit from the +-band band
  bool settled = false;          // the last sample was inside the band
};

// Feed every sample (t, y) in time order; band_fraction = 0.05 for the thesis' 5 %.
void step_metrics_update(const StepReferenceParams& p, StepMetricsState& s, double t_s, double y_m,
                         double band_fraction = 0.05) noexcept;
StepMetrics step_metrics_result(const StepReferenceParams& p, const StepMetricsState& s, double last_y_m,
                                double band_fraction = 0.05) noexcept;

}  // namespace talus::laws
