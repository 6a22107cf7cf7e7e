#include "stride_plan_file.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "talus/adaptive/backstepping_law.hpp"
#include "talus/config.hpp"

namespace talus::controller {

StridePlanFile load_stride_plan(const std::string& path) {
  using config::Range;
  const config::ConfigNode root = config::ConfigNode::load_file(path);
  const config::ConfigNode n = root.child("stride_plan");
  StridePlanFile f;
  f.weight_kg = n.required<double>("weight_kg", Range<double>{1.0, 300.0});
  f.heel.period_s = n.required<double>("period_s", Range<double>{0.5, 2.0});
  f.limit_fill = n.required<double>("limit_fill", Range<double>{0.05, 1.0});
  f.rms_vs_reference_m = n.optional<double>("rms_vs_reference_m", 0.0, Range<double>{0.0, 0.1});
  const std::vector<double> c = n.required_list("heel_offset_m", 1, 2 * laws::kMaxPlanHarmonics + 1,
                                                Range<double>{-kMaxPlanOffsetM, kMaxPlanOffsetM});
  if (c.size() % 2 == 0)
    n.fail("heel_offset_m", "needs 2J + 1 values ([c0, a_1, b_1, ...]), got " + std::to_string(c.size()));
  double sum = 0.0;
  for (double v : c) sum += std::abs(v);
  if (sum > kMaxPlanOffsetM)
    n.fail("heel_offset_m", "the offset could reach " + std::to_string(sum * 1e3) +
                                " mm (sum of |c|); a plan moves the heel by at most " +
                                std::to_string(kMaxPlanOffsetM * 1e3) + " mm");
  for (std::size_t i = 0; i < c.size(); ++i) f.heel.coefficients[i] = c[i];
  f.heel.harmonics = static_cast<int>(c.size() / 2);
  f.heel.enabled = true;
  if (n.has("heel_force_mps2")) {
    f.heel_force_mps2 = n.required_list("heel_force_mps2", 1, 2 * adaptive::kMaxPhaseHarmonics + 1,
                                        Range<double>{-kMaxPlanHeelForceMps2, kMaxPlanHeelForceMps2});
    if (f.heel_force_mps2.size() % 2 == 0)
      n.fail("heel_force_mps2",
             "needs 2J + 1 values ([c0, a_1, b_1, ...]), got " + std::to_string(f.heel_force_mps2.size()));
    double force = 0.0;
    for (double v : f.heel_force_mps2) force += std::abs(v);
    if (force > kMaxPlanHeelForceMps2)
      n.fail("heel_force_mps2", "the heel force could reach " + std::to_string(force) +
                                    " m/s^2 (sum of |c|); a plan's is at most " +
                                    std::to_string(kMaxPlanHeelForceMps2) + " m/s^2");
  }
  root.finish();
  return f;
}

namespace {
std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}
}  // namespace

void write_stride_plan(const StridePlanFile& p, const std::string& path, const std::string& header_comment) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error("cannot write " + tmp);
    auto list = [&](const double* v, std::size_t n) {
      out << '[';
      for (std::size_t i = 0; i < n; ++i) out << (i ? ", " : "") << fmt(v[i]);
      out << "]\n";
    };
    out << header_comment;
    char b[160];
    out << "stride_plan:\n";
    std::snprintf(b, sizeof b, "  %-32s # the subject it was made for [kg]\n",
                  ("weight_kg: " + fmt(p.weight_kg)).c_str());
    out << b;
    std::snprintf(b, sizeof b, "  %-32s # the stride it was made for [s]\n",
                  ("period_s: " + fmt(p.heel.period_s)).c_str());
    out << b;
    std::snprintf(b, sizeof b, "  %-32s # share of the current and back-EMF limits it uses\n",
                  ("limit_fill: " + fmt(p.limit_fill)).c_str());
    out << b;
    std::snprintf(b, sizeof b, "  %-32s # its heel against the reference [m]\n",
                  ("rms_vs_reference_m: " + fmt(p.rms_vs_reference_m)).c_str());
    out << b;
    out << "  # delta(phi) = c0 + sum_j a_j cos(2 pi j phi) + b_j sin(2 pi j phi) [m], and a_4 d along the plan "
           "[m/s^2]\n";
    out << "  heel_offset_m: ";
    list(p.heel.coefficients, 2 * static_cast<std::size_t>(p.heel.harmonics) + 1);
    if (!p.heel_force_mps2.empty()) {
      out << "  heel_force_mps2: ";
      list(p.heel_force_mps2.data(), p.heel_force_mps2.size());
    }
    if (!out.flush()) {
      out.close();
      std::filesystem::remove(tmp);
      throw std::runtime_error("cannot write " + tmp);
    }
  }
  std::filesystem::rename(tmp, path);  // the plan is replaced whole or not at all
}

}  // namespace talus::controller
