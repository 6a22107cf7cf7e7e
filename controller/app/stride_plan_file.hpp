#pragma once
// A subject's stride plan on disk (controller.yaml `reference.plan_file`), written by
// `talus sim --write-plan` before the trial and read by talus-controller and talus-sim alike.
//
//   stride_plan:
//     weight_kg: 58            # the subject it was made for (informational)
//     period_s: 1.4925         # the stride period it was made for; used only within plan_period_tolerance
//     limit_fill: 1.0          # share of the actuator's current and back-EMF limits the plan uses
//     rms_vs_reference_m: ...  # the plan's own heel against the reference (its floor)
//     heel_offset_m: [c0, a_1, b_1, ...]        # delta(phi), stride_plan.hpp (2J + 1 values, J <= 64)
//     heel_force_mps2: [c0, a_1, b_1, ...]      # a_4 d along the plan: the adaptive phase model's prior
//
// Every value is checked (finite, bounded, odd lengths); errors name file:line:key. Writing is
// whole or not at all (temp file + rename).
#include <string>
#include <vector>

#include "talus/laws/stride_plan.hpp"

namespace talus::controller {

struct StridePlanFile {
  laws::StridePlan heel;                // enabled, harmonics, coefficients, period_s
  std::vector<double> heel_force_mps2;  // empty: no prior for the phase model
  double weight_kg = 0.0, limit_fill = 1.0, rms_vs_reference_m = 0.0;
};

// The largest offset a plan may ask of the heel: |delta| <= sum |c| <= this. A plan moves the
// heel early by a few mm; more is a broken file, not a plan.
inline constexpr double kMaxPlanOffsetM = 0.02;
// The largest heel force a plan may give the phase model, |a_4 d| <= sum |c| [m/s^2]: 10 kN on the
// 0.5 kg heel, far above a walking subject's (the shipped plan's sum is 715).
inline constexpr double kMaxPlanHeelForceMps2 = 2.0e4;

StridePlanFile load_stride_plan(const std::string& path);
void write_stride_plan(const StridePlanFile& plan, const std::string& path, const std::string& header_comment);

}  // namespace talus::controller
