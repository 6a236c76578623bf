#include "core/timing.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "core/control.h"
#include "pipeline/run.h"
#include "test_util.h"

namespace vsplan {
namespace {

using testing_util::LoadPaperScenario;

PlanResult PlanOf(const Scenario& sc) {
  std::string e;
  auto planner = BuiltinRegistry().Create(sc.planner, sc.planner_options, &e);
  EXPECT_TRUE(planner) << e;
  const PlanningProblem p = MakeProblem(sc, &e);
  return planner->Solve(p, Termination{});
}

// The limits of docs/simulation.md's timing comparison (and of bench/suites/timing.yaml).
TimingLimits PaperLimits() {
  TimingLimits l;
  l.max_image_speed_pxps = 100.0;
  l.max_linear_mps = 0.1;
  l.max_angular_radps = 0.5;
  l.max_linear_mps2 = 0.2;
  l.max_angular_radps2 = 1.0;
  l.max_joint_velocity = 0.5;
  l.max_joint_acceleration = 1.0;
  return l;
}

TEST(TimingLimits, DefaultsAreNoLimitAndTheLawNeedsAVelocityLimit) {
  TimingLimits l;
  EXPECT_FALSE(l.Any());
  std::string e;
  EXPECT_FALSE(l.IsValid(&e));
  EXPECT_NE(e.find("at least one velocity limit"), std::string::npos) << e;
  l.max_linear_mps2 = -1.0;
  l.max_linear_mps = 1.0;
  EXPECT_FALSE(l.IsValid(&e));
  EXPECT_EQ(e.rfind("timing.max_linear_mps2:", 0), 0u) << e;
  EXPECT_TRUE(PaperLimits().IsValid(&e)) << e;
}

// Every limit at every planned sample of the topp law on the two paper scenarios: the stage constraints at both
// ends of each stage (MaxRelativeViolation), and, recomputed independently through the reference the tracking
// law follows (ReferenceTrajectory with the time law), the image speed of every point at every knot time.
void CheckLimitsAtEverySample(const std::string& name) {
  SCOPED_TRACE(name);
  // On the paper's plan (its exact form: pseudo-inverse forces, raise_gains, no joint fade), the plan
  // docs/simulation.md's figures were measured on; under the default (gradient) plan of joint_limits the topp
  // law's image speed peaks at 38 px/s, under half its limit, so the room check below would not apply.
  const Scenario sc = LoadPaperScenario(name, {"planner.options.repulsion=pseudo_inverse",
                                               "planner.options.escape=raise_gains",
                                               "planner.options.joint_fade_radius=0"});
  const PlanResult plan = PlanOf(sc);
  ASSERT_EQ(plan.status, Status::kSuccess);
  const TimingLimits lim = PaperLimits();
  TimingPath path;
  std::string note, e;
  ASSERT_TRUE(BuildTimingPath(plan, sc.control.ReferencePeriod(), 1.0, lim, &path, &note, &e)) << e;
  ReferenceTrajectory ref;
  ASSERT_TRUE(BuildReference(plan, sc.control.ReferencePeriod(), &ref, &e)) << e;
  ASSERT_TRUE(ToppRa(path, &ref.time_law, &e)) << e;
  EXPECT_LE(MaxRelativeViolation(path, ref.time_law), 1e-9);
  const auto& t = ref.time_law.t();
  ASSERT_EQ(t.size(), plan.image_px.size());
  double peak = 0.0;
  for (size_t k = 0; k < t.size(); ++k) {
    ImageVec s, ds;
    ref.Evaluate(t[k] + (k + 1 == t.size() ? -1e-12 : 0.0), &s, &ds, nullptr);
    EXPECT_NEAR((s - plan.image_px[k]).norm(), 0.0, 1e-6) << k;
    for (int j = 0; j < ds.size() / 2; ++j) {
      const double v = ds.segment<2>(2 * j).norm();
      peak = std::max(peak, v);
      EXPECT_LE(v, lim.max_image_speed_pxps * (1.0 + 1e-9)) << "knot " << k << " point " << j;
    }
  }
  EXPECT_GT(peak, 0.5 * lim.max_image_speed_pxps);  // the law uses the room it has
  // At rest at both ends.
  EXPECT_EQ(ref.time_law.x().front(), 0.0);
  EXPECT_EQ(ref.time_law.x().back(), 0.0);
  // Uniform timing at the same peaks: every limit met at every knot with pdot = 1/f, pddot = 0.
  const double f = UniformSlowdown(path);
  ASSERT_GT(f, 0.0);
  for (const auto& st : path.stages)
    for (const auto& c : st) EXPECT_LE(c.b / (f * f) + c.c, 1e-12 * std::abs(c.c));
  const double uniform_s = f * path.p.back();
  ::testing::Test::RecordProperty("topp_s", std::to_string(ref.time_law.duration_s()));
  ::testing::Test::RecordProperty("uniform_s", std::to_string(uniform_s));
  std::printf("%s: topp %.3f s, uniform at the same peaks %.3f s (f = %.4f), %zu stages\n", name.c_str(),
              ref.time_law.duration_s(), uniform_s, f, path.p.size());
}

TEST(Topp, EveryLimitRespectedAtEverySampleOnKnownPlanar) { CheckLimitsAtEverySample("known_planar"); }
TEST(Topp, EveryLimitRespectedAtEverySampleOnJointLimits) { CheckLimitsAtEverySample("joint_limits"); }

// A straight joint path of length L under an acceleration limit A alone (velocity limit out of reach): the
// time-optimal law is bang-bang, 2 sqrt(L / A). The discrete law (constant u per stage, the last stage at half
// its largest speed^2 at least) is within 2 % of it on 400 stages.
TEST(Topp, BangBangOnAStraightPathUnderAnAccelerationLimit) {
  PlanResult plan;
  const int N = 401;
  const double L = 1.2, A = 0.8;
  for (int k = 0; k < N; ++k) {
    ImageVec s(2);
    s << 320.0, 240.0;
    plan.image_px.push_back(s);
    Joints q = Joints::Zero();
    q(2) = L * k / (N - 1);
    plan.joints.push_back(q);
  }
  TimingLimits lim;
  lim.max_joint_velocity = 100.0;
  lim.max_joint_acceleration = A;
  TimingPath path;
  std::string note, e;
  ASSERT_TRUE(BuildTimingPath(plan, 0.01, 1.0, lim, &path, &note, &e)) << e;
  EXPECT_EQ(note, "");
  TimeLaw law;
  ASSERT_TRUE(ToppRa(path, &law, &e)) << e;
  EXPECT_LE(MaxRelativeViolation(path, law), 1e-9);
  EXPECT_NEAR(law.duration_s(), 2.0 * std::sqrt(L / A), 0.02 * 2.0 * std::sqrt(L / A));
  EXPECT_GE(law.duration_s(), 2.0 * std::sqrt(L / A) * (1.0 - 1e-9));  // never faster than the optimum
  // Velocity limit only: L / V plus nothing (an instant start, the last stage at half speed^2 at least).
  lim.max_joint_acceleration = 0.0;
  lim.max_joint_velocity = 0.3;
  ASSERT_TRUE(BuildTimingPath(plan, 0.01, 1.0, lim, &path, &note, &e)) << e;
  ASSERT_TRUE(ToppRa(path, &law, &e)) << e;
  EXPECT_NEAR(law.duration_s(), L / 0.3, 0.02 * L / 0.3);
}

// Random smooth joint paths and random limits (fixed seed): the law exists and respects every limit at every
// stage; the time map is monotone and ends at the end of the path.
TEST(Topp, RandomPathsRespectEveryLimit) {
  std::mt19937 rng(1515);
  std::uniform_real_distribution<double> U(-1.0, 1.0), P(0.2, 2.0);
  for (int trial = 0; trial < 50; ++trial) {
    PlanResult plan;
    const int N = 20 + trial;
    Vector6d a, w;
    for (int i = 0; i < 6; ++i) {
      a(i) = U(rng);
      w(i) = P(rng);
    }
    for (int k = 0; k < N; ++k) {
      const double s = static_cast<double>(k) / (N - 1);
      ImageVec im(2);
      im << 320.0 + 200.0 * std::sin(3.0 * s * w(0)), 240.0 + 100.0 * std::cos(2.0 * s * w(1));
      plan.image_px.push_back(im);
      Joints q;
      for (int i = 0; i < 6; ++i) q(i) = a(i) * std::sin(w(i) * 4.0 * s);
      plan.joints.push_back(q);
    }
    TimingLimits lim;
    lim.max_image_speed_pxps = 50.0 + 200.0 * P(rng);
    lim.max_joint_velocity = P(rng);
    lim.max_joint_acceleration = P(rng);
    TimingPath path;
    std::string note, e;
    ASSERT_TRUE(BuildTimingPath(plan, 0.04, 1.0, lim, &path, &note, &e)) << e;
    TimeLaw law;
    ASSERT_TRUE(ToppRa(path, &law, &e)) << "trial " << trial << ": " << e;
    EXPECT_LE(MaxRelativeViolation(path, law), 1e-9) << "trial " << trial;
    double p_prev = -1.0;
    for (double t = 0.0; t <= law.duration_s() + 0.1; t += 0.01) {
      double p, pdot;
      law.Map(t, &p, &pdot);
      EXPECT_GE(p, p_prev - 1e-12) << "trial " << trial << " t " << t;
      EXPECT_GE(pdot, 0.0);
      p_prev = p;
    }
    EXPECT_NEAR(p_prev, path.p.back(), 1e-12);
  }
}

// The scenario keys: timing.law topp with limits runs; an unknown law, a negative limit, topp without a
// velocity limit are refused with the key.
TEST(TimingScenario, KeysAreReadAndChecked) {
  Scenario sc;
  std::string e;
  const std::string path = testing_util::SourcePath("bench/scenarios/paper/known_planar.yaml");
  EXPECT_TRUE(LoadScenario(path, {"timing.law=topp", "timing.max_image_speed_pxps=80"}, &sc, &e)) << e;
  EXPECT_TRUE(sc.timing.topp);
  EXPECT_EQ(sc.timing.limits.max_image_speed_pxps, 80.0);
  EXPECT_FALSE(LoadScenario(path, {"timing.law=fast"}, &sc, &e));
  EXPECT_NE(e.find("timing.law: expected uniform or topp, got 'fast'"), std::string::npos) << e;
  EXPECT_TRUE(LoadScenario(path, {"timing.law=uniform", "timing.max_joint_velocity=0.5"}, &sc, &e)) << e;
  EXPECT_FALSE(sc.timing.topp);
  EXPECT_EQ(sc.timing.limits.max_joint_velocity, 0.5);
  EXPECT_FALSE(LoadScenario(path, {"timing.law=topp", "timing.max_linear_mps=-1"}, &sc, &e));
  EXPECT_NE(e.find("timing.max_linear_mps"), std::string::npos) << e;
  EXPECT_FALSE(LoadScenario(path, {"timing.law=topp"}, &sc, &e));
  EXPECT_NE(e.find("velocity limit"), std::string::npos) << e;
  EXPECT_FALSE(LoadScenario(path, {"timing.law=topp", "timing.max_image_speed=3"}, &sc, &e));
  EXPECT_NE(e.find("timing"), std::string::npos) << e;
}

// The closed loop with the topp law: the reference takes the law's time, the run succeeds, and the recorded
// reference is the planned path (the same first and last images).
TEST(TimingScenario, ToppRunFollowsTheSamePath) {
  Scenario sc = LoadPaperScenario("known_planar", {"timing.law=topp", "timing.max_image_speed_pxps=100",
                                                   "timing.max_linear_mps=0.1", "timing.max_angular_radps=0.5",
                                                   "timing.max_linear_mps2=0.2", "timing.max_angular_radps2=1"});
  RunOutput out;
  std::string e;
  ASSERT_TRUE(RunScenario(sc, BuiltinRegistry(), "", &out, &e)) << e;
  EXPECT_EQ(out.summary.status, Status::kSuccess) << out.summary.message;
  ASSERT_TRUE(out.simulated);
  EXPECT_GT(out.summary.reference_duration_s, 0.0);
  EXPECT_LT(out.summary.reference_duration_s, 24.36);  // the uniform law of the file takes 24.36 s
  EXPECT_NEAR((out.record.s_ref_px.front() - out.plan.image_px.front()).norm(), 0.0, 1e-9);
  EXPECT_NEAR((out.record.s_ref_px.back() - out.plan.image_px.back()).norm(), 0.0, 1e-9);
  // uniform with the same limits: the knot spacing at which the peaks meet the limits.
  sc.timing.topp = false;
  RunOutput uni;
  ASSERT_TRUE(RunScenario(sc, BuiltinRegistry(), "", &uni, &e)) << e;
  EXPECT_EQ(uni.summary.status, Status::kSuccess) << uni.summary.message;
  EXPECT_GT(uni.summary.reference_duration_s, out.summary.reference_duration_s);
}

}  // namespace
}  // namespace vsplan
