// vsplan's classical IBVS step gives ViSP 3.5's vpServo::computeControlLaw twist on the same inputs
// (bench/visp_compare.h). Built and run only where ViSP is installed.
#include <gtest/gtest.h>

#include <string>

#include "bench/visp_compare.h"
#include "test_util.h"

namespace vsplan {
namespace {

TEST(VispControl, SameTwistAsComputeControlLaw) {
  Scenario sc;
  std::string e;
  ASSERT_TRUE(LoadScenario(std::string(VSPLAN_SOURCE_DIR) + "/bench/scenarios/paper/known_planar.yaml", {}, &sc, &e))
      << e;
  int compared = 0;
  for (double fraction : {0.0, 0.1, 0.25, 0.5, 0.75, 0.9, 0.99}) {
    for (double gain : {0.1, 0.5, 2.0}) {
      visp_compare::Inputs in;
      if (!visp_compare::MakeInputs(sc, fraction, gain, &in, &e)) continue;
      visp_compare::VsplanStep ours(in);
      visp_compare::VispStep visp(in);
      Vector6d tw;
      vpColVector v;
      ASSERT_TRUE(ours.Compute(in.s_px, in.Z_m, &tw));
      visp.Compute(in.s_px, in.Z_m, &v);
      ASSERT_EQ(v.size(), 6u);
      EXPECT_LE(visp_compare::RelativeDifference(tw, v), 1e-9) << "fraction " << fraction << ", gain " << gain;
      ++compared;
    }
  }
  EXPECT_GE(compared, 15);  // most of the line is in view
}

}  // namespace
}  // namespace vsplan
