#pragma once
// Force command -> motor current command, thesis eq. 3.1 (T = F_a p / (2 pi eta)) and i = T / c_t,
// with saturation at the configured current limit (reported).
//
// Defaults: CPC SFK 08x02 ball screw, lead p = 2 mm, eta = 0.90 (Sec. 3.1); Maxon RE 40 150 W
// 24 V (order 148877) torque constant c_t = 30.2 mNm/A (Appendix A Fig. A.1); limit 5 A
// (Sec. 5: 24 V / 5 A supply of the NI 9505). 1 A <-> 85.4 N, so 5 A <-> 427 N.
namespace talus::laws {

struct ForceToCurrentParams {
  double lead_m = 0.002;
  double efficiency = 0.90;  // eq. 3.1, driving
  double torque_constant_nm_per_a = 0.0302;
  double current_limit_a = 5.0;  // symmetric, |i| <= limit
  // Eq. 3.1 is the driving case. With power_aware, when the load back-drives the screw
  // (F * v1 < 0) the motor only has to hold F * p * eta_back / (2 pi) (not in the thesis).
  bool power_aware = false;
  double backdrive_efficiency = 0.889;
};

struct CurrentCommand {
  double current_a = 0.0;        // after saturation (what is sent to the drive)
  double current_unsat_a = 0.0;  // before saturation
  double force_applied_n = 0.0;  // force equivalent of current_a (same efficiency branch)
  bool saturated = false;
};

// Motor torque [N m] needed for axial force F (eq. 3.1).
double screw_torque_nm(double force_n, double lead_m, double efficiency);

// v1_mps: nut velocity, used only when power_aware.
CurrentCommand force_to_current(double force_n, const ForceToCurrentParams& p, double v1_mps = 0.0) noexcept;
// The same, the current confined to [lo_a, hi_a] (within +-current_limit_a; lo_a <= hi_a): a
// rate or ramp limit on the command counts as saturation like the limit itself.
CurrentCommand force_to_current(double force_n, const ForceToCurrentParams& p, double v1_mps, double lo_a,
                                double hi_a) noexcept;

// Force limit equivalent to the current limit (driving branch).
double force_limit_n(const ForceToCurrentParams& p);

}  // namespace talus::laws
