// Proves each third-party dependency (OMPL, NLopt, Ceres, OpenCV) compiles, links and runs.
// Includes no third-party header: the work happens in deps_<lib>.cc.
#include <array>
#include <string>

#include <gtest/gtest.h>

#include "deps_smoke.h"

namespace vsplan::deps {
namespace {

TEST(DepsTest, OmplRrtConnectAroundDisc) {
  double length = 0.0, straight = 0.0;
  bool valid = false;
  std::string error;
  ASSERT_TRUE(OmplSmoke(&length, &straight, &valid, &error)) << error;
  EXPECT_DOUBLE_EQ(straight, 8.0);
  EXPECT_TRUE(valid);
  EXPECT_GE(length, straight);
}

TEST(DepsTest, NloptSlsqpConstrainedQuadratic) {
  std::array<double, 2> x{};
  double f = 0.0;
  std::string error;
  ASSERT_TRUE(NloptSmoke(&x, &f, &error)) << error;
  // Projection of (1, 2) onto x0 + x1 = 2.
  EXPECT_NEAR(x[0], 0.5, 1e-6);
  EXPECT_NEAR(x[1], 1.5, 1e-6);
  EXPECT_NEAR(f, 0.5, 1e-6);
}

TEST(DepsTest, CeresExponentialFit) {
  constexpr double kM = 0.3, kC = 0.1;
  double m = 0.0, c = 0.0;
  std::string error;
  ASSERT_TRUE(CeresSmoke(kM, kC, &m, &c, &error)) << error;
  EXPECT_NEAR(m, kM, 1e-6);
  EXPECT_NEAR(c, kC, 1e-6);
}

TEST(DepsTest, OpencvSolvePnpIppe) {
  const std::array<double, 3> rvec = {0.1, -0.2, 0.05};
  const std::array<double, 3> tvec = {0.05, -0.03, 1.0};
  std::array<double, 3> r{}, t{};
  std::string error;
  ASSERT_TRUE(OpencvSmoke(rvec, tvec, &r, &t, &error)) << error;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(t[i], tvec[i], 1e-6) << "translation component " << i;
    EXPECT_NEAR(r[i], rvec[i], 1e-6) << "rotation component " << i;
  }
}

}  // namespace
}  // namespace vsplan::deps
