// The subject's stride plan on disk (controller.yaml reference.plan_file; talus-sim --write-plan):
// the shipped one is what the plant gives today, a written plan reads back as written, and a bad
// file is refused with file:line:key.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "error_of.hpp"
#include "stride_plan_file.hpp"
#include "talus/config.hpp"
#include "talus/simrun/run_config.hpp"
#include "talus/simrun/tables.hpp"
#include "talus/system_config.hpp"

using namespace talus::simrun;
using talus::controller::StridePlanFile;

namespace {
const std::string kSrc = std::string(TALUS_SOURCE_DIR) + "/config/";

using talus::testing::error_of;

std::string write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

const char* kGood =
    "stride_plan:\n"
    "  weight_kg: 58\n"
    "  period_s: 1.5\n"
    "  limit_fill: 1\n"
    "  heel_offset_m: [1.0e-4, 2.0e-4, -1.0e-4]\n"
    "  heel_force_mps2: [9.0, 100.0, -14.0]\n";
}  // namespace

TEST(StridePlanFile, ShippedPlanIsWhatThePlantGivesToday) {
  // config/plans/subject-2.yaml is derived data: made from plant/sim-sea.yaml, the wearer model and
  // controller.yaml's model by talus-sim --write-plan. When one of them changes, this fails until the
  // plan is written again (the command is in the file's header).
  // The same for its headroom plan (plans/subject-2-headroom.yaml, on 78 % of the limits).
  Table73Options o;
  apply_controller_file(kSrc + "controller.yaml", o.base);
  ASSERT_TRUE(o.base.controller.reference.plan.enabled) << "controller.yaml ships the default subject's plan";
  for (const char* file : {"plans/subject-2.yaml", "plans/subject-2-headroom.yaml"}) {
    SCOPED_TRACE(file);
    const auto shipped = talus::controller::load_stride_plan(kSrc + file);
    const auto now = table73_stride_plan(o, shipped.weight_kg, 1.0 / shipped.heel.period_s, shipped.limit_fill,
                                         shipped.heel.harmonics);
    double max_diff = 0.0;
    for (int i = 0; i < 1000; ++i) {
      const double ph = i / 1000.0;
      const double a = talus::laws::stride_plan_offset(shipped.heel, ph, shipped.heel.period_s).z_m;
      const double b = talus::laws::stride_plan_offset(now.heel, ph, now.heel.period_s).z_m;
      max_diff = std::max(max_diff, std::abs(a - b));
    }
    double df = 0.0, f = 0.0;
    ASSERT_EQ(shipped.heel_force_mps2.size(), now.heel_force_mps2.size());
    for (std::size_t i = 0; i < now.heel_force_mps2.size(); ++i) {
      df += std::pow(shipped.heel_force_mps2[i] - now.heel_force_mps2[i], 2);
      f += std::pow(now.heel_force_mps2[i], 2);
    }
    std::printf("shipped plan against the plant today: heel offset %.2e mm apart at most, heel force %.2e relative\n",
                max_diff * 1e3, std::sqrt(df / f));
    EXPECT_LT(max_diff, 1e-5) << "regenerate: the command is in the file's header";
    EXPECT_LT(std::sqrt(df / f), 1e-3);
    // It is the default subject's: bridge.yaml's weight and stride.
    EXPECT_EQ(shipped.weight_kg, 58.0);
    EXPECT_NEAR(shipped.heel.period_s, 1.4925, 1e-3);
  }
}

TEST(StridePlanFile, AWrittenPlanReadsBackAsWritten) {
  StridePlanFile p = talus::controller::load_stride_plan(write("good-plan.yaml", kGood));
  EXPECT_TRUE(p.heel.enabled);
  EXPECT_EQ(p.heel.harmonics, 1);
  EXPECT_EQ(p.heel.period_s, 1.5);
  p.heel.coefficients[1] = 1.23456789e-4;
  p.rms_vs_reference_m = 8.9e-4;
  const std::string path = ::testing::TempDir() + "round-trip.yaml";
  talus::controller::write_stride_plan(p, path, "# a test\n");
  const StridePlanFile q = talus::controller::load_stride_plan(path);
  EXPECT_EQ(q.heel.harmonics, 1);
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(q.heel.coefficients[i], p.heel.coefficients[i]);
  EXPECT_EQ(q.heel_force_mps2, p.heel_force_mps2);
  EXPECT_DOUBLE_EQ(q.heel.period_s, 1.5);
  EXPECT_NEAR(q.rms_vs_reference_m, 8.9e-4, 1e-9);
}

TEST(StridePlanFile, BadPlansAreRefusedWithFileLineAndKey) {
  const std::string good = kGood;
  struct Case {
    const char* from;
    const char* to;
    const char* want;
  };
  for (const Case& c :
       {Case{"[1.0e-4, 2.0e-4, -1.0e-4]", "[1.0e-4, 2.0e-4]", "stride_plan.heel_offset_m: needs 2J + 1"},
        Case{"[1.0e-4, 2.0e-4, -1.0e-4]", "[1.0e-2, 1.0e-2, -1.0e-2]", "the offset could reach 30"},
        Case{"[1.0e-4, 2.0e-4, -1.0e-4]", "[1.0e-4, .nan, -1.0e-4]", "stride_plan.heel_offset_m"},
        Case{"  period_s: 1.5\n", "", "missing required key 'period_s'"},
        Case{"[9.0, 100.0, -14.0]", "[9.0, 15000.0, -14000.0]", "the heel force could reach"},
        Case{"  period_s: 1.5\n", "  period_s: 3.5\n", "stride_plan.period_s: 3.5 is out of range"},
        Case{"  limit_fill: 1\n", "  limit_fill: 1\n  limt_fill: 1\n", "unknown key"}}) {
    std::string text = good;
    text.replace(text.find(c.from), std::string(c.from).size(), c.to);
    const std::string path = write("bad-plan.yaml", text);
    const std::string e = error_of([&] { talus::controller::load_stride_plan(path); });
    EXPECT_NE(e.find(path + ":"), std::string::npos) << c.to << " -> " << e;
    EXPECT_NE(e.find(c.want), std::string::npos) << c.to << " -> " << e;
  }
}

TEST(StridePlanFile, ControllerYamlNamingAMissingPlanSaysWhichKey) {
  Table73Options o;
  const std::string path = write("controller-missing-plan.yaml", "reference:\n  plan_file: plans/nobody.yaml\n");
  const std::string e = error_of([&] { apply_controller_file(path, o.base); });
  EXPECT_NE(e.find(path + ":2:"), std::string::npos) << e;
  EXPECT_NE(e.find("reference.plan_file"), std::string::npos) << e;
  EXPECT_NE(e.find("does not exist"), std::string::npos) << e;
}

TEST(StridePlanFile, ThePidFeedingAPlansHeelForceNeedsAPlan) {
  Table73Options o;
  const std::string path =
      write("controller-pid-force-no-plan.yaml", "reference:\n  plan_file: \"\"\n  plan_pid_heel_force: true\n");
  const std::string e = error_of([&] { apply_controller_file(path, o.base); });
  EXPECT_NE(e.find(path + ":3:"), std::string::npos) << e;
  EXPECT_NE(e.find("reference.plan_pid_heel_force"), std::string::npos) << e;
  EXPECT_NE(e.find("needs a stride plan"), std::string::npos) << e;
}
