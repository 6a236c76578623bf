// Rows (core/rows.h): images and depths as flat rows, read like a vector of vectors.
#include <cmath>

#include <gtest/gtest.h>

#include "core/planner.h"
#include "core/rows.h"
#include "core/scenario.h"
#include "test_util.h"

namespace vsplan {
namespace {

ImageVec Image(int n_points, double base) {
  ImageVec s(2 * n_points);
  for (int i = 0; i < s.size(); ++i) s(i) = base + 0.25 * i;
  return s;
}

TEST(Rows, ReadsLikeAVectorOfVectors) {
  Rows rows;
  EXPECT_TRUE(rows.empty());
  rows.push_back(Image(4, 10.0));
  PointVec Z(4);
  Z << 1.0, 2.0, 3.0, 4.0;
  rows.push_back(Image(4, 20.0));
  rows.push_back(0.5 * Image(4, 20.0) + 0.5 * Image(4, 30.0));  // an expression, evaluated into the row
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows.dim(), 8);
  EXPECT_EQ(ImageVec(rows.front()), Image(4, 10.0));
  EXPECT_EQ(ImageVec(rows[1]), Image(4, 20.0));
  EXPECT_EQ(ImageVec(rows.back()), ImageVec(0.5 * Image(4, 20.0) + 0.5 * Image(4, 30.0)));
  size_t k = 0;
  for (const auto& r : rows) {
    EXPECT_EQ(r.size(), 8);
    EXPECT_EQ(r(0), rows[k](0));
    ++k;
  }
  EXPECT_EQ(k, 3u);
  // Rows of one set of depths each.
  Rows depths;
  depths.push_back(Z);
  EXPECT_EQ(depths.dim(), 4);
  EXPECT_EQ(PointVec(depths[0]), Z);
}

// A row of the wrong length leaves a NaN where a number is missing or was dropped, which MalformedPlan refuses
// (core/planner.h): cutting a longer row would drop its numbers without a trace.
TEST(Rows, PadsAShortRowWithNaNAndStoresALongOneAsNaN) {
  Rows rows;
  rows.push_back(Image(4, 0.0));
  rows.push_back(Image(3, 5.0));
  rows.push_back(Image(5, 7.0));
  rows.push_back(Image(4, 9.0));
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows.dim(), 8);
  EXPECT_EQ(rows[1].head(6), Image(3, 5.0));
  EXPECT_TRUE(std::isnan(rows[1](6)) && std::isnan(rows[1](7)));
  for (int i = 0; i < 8; ++i) EXPECT_TRUE(std::isnan(rows[2](i))) << i;
  EXPECT_EQ(ImageVec(rows[3]), Image(4, 9.0));  // the rows after it are whole
}

TEST(Rows, AppendResizeAndWriteInPlace) {
  Rows a, b;
  for (int k = 0; k < 3; ++k) a.push_back(Image(4, k));
  for (int k = 0; k < 4; ++k) b.push_back(Image(4, 100.0 + k));
  a.append(b, 1);  // b continues a from its first row, which is dropped
  ASSERT_EQ(a.size(), 6u);
  EXPECT_EQ(ImageVec(a[3]), Image(4, 101.0));
  EXPECT_EQ(ImageVec(a.back()), Image(4, 103.0));
  Rows c;
  c.append(b);
  EXPECT_EQ(c.size(), 4u);
  EXPECT_EQ(c.dim(), 8);
  a.resize(2);
  EXPECT_EQ(a.size(), 2u);
  EXPECT_EQ(ImageVec(a.back()), Image(4, 1.0));
  a.mutable_back() = Image(4, 50.0);
  a.mutable_row(0)(3) = -1.0;
  EXPECT_EQ(ImageVec(a[1]), Image(4, 50.0));
  EXPECT_EQ(a[0](3), -1.0);
  a.pop_back();
  EXPECT_EQ(a.size(), 1u);
  a.clear();
  EXPECT_TRUE(a.empty());
  EXPECT_EQ(a.dim(), 0);
}

// Rows reserved up front take the rows without moving: the storage a plan reserves once is where it writes.
TEST(Rows, ReservedRowsDoNotMove) {
  Rows rows;
  rows.reserve(100, 8);
  EXPECT_GE(rows.capacity(), 100u);
  rows.push_back(Image(4, 0.0));
  const double* first = rows.data();
  for (int k = 1; k < 100; ++k) rows.push_back(Image(4, k));
  EXPECT_EQ(rows.data(), first);
  EXPECT_EQ(rows.size(), 100u);
}

// Every planner family's plan keeps 2n doubles per image and n per set of depths (not room for kMaxPoints).
TEST(Rows, PlansStoreTwoNAndNDoublesPerPose) {
  const Scenario sc = testing_util::LoadPaperScenario("known_planar");
  const PlanningProblem p = MakeProblem(sc);
  const int n = p.n_points();
  for (const char* name : {"potential_field", "straight_line", "image_line", "ompl_rrtconnect", "nlopt_slsqp"}) {
    std::string e;
    auto planner = BuiltinRegistry().Create(name, BuiltinRegistry().AcceptedOptions(name, sc.planner_options), &e);
    ASSERT_NE(planner, nullptr) << name << ": " << e;
    const PlanResult r = planner->Solve(p, Termination{});
    ASSERT_FALSE(r.image_px.empty()) << name << ": " << r.message;
    EXPECT_EQ(r.image_px.dim(), 2 * n) << name;
    EXPECT_EQ(r.depths.dim(), n) << name;
    EXPECT_EQ(r.depths.size(), r.image_px.size()) << name;
    for (const auto& s : r.image_px) ASSERT_TRUE(s.allFinite()) << name;
    for (const auto& Z : r.depths) ASSERT_TRUE(Z.allFinite()) << name;
  }
}

}  // namespace
}  // namespace vsplan
