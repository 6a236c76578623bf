// No heap allocation inside a planner step or a control step: malloc is interposed and counted.
#include <dlfcn.h>

#include <atomic>
#include <cstdlib>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "core/control.h"
#include "core/interaction.h"
#include "core/sim.h"
#include "pipeline/run.h"
#include "planners/potential_field/potential_field.h"
#include "test_util.h"

#include "malloc_counter.h"

namespace vsplan {
namespace {

TEST(NoHeap, MallocCounterSeesAnAllocation) {
  g_mallocs = 0;
  g_counting = true;
  void* volatile p = std::malloc(64);  // volatile: the compiler may not drop an unused malloc/free pair
  g_counting = false;
  std::free(p);
  EXPECT_EQ(g_mallocs.load(), 1);
}

TEST(NoHeap, PotentialFieldStepWithBothPotentials) {
  const Scenario sc = testing_util::LoadPaperScenario("joint_limits");
  const PlanningProblem p = MakeProblem(sc);
  PotentialFieldOptions opt;
  opt.alpha_px = 200.0;  // both repulsions active
  opt.joint_influence = 0.45;
  Vector6d Y = PoseToY(p.desired_T_initial);
  Joints q = p.q_initial;
  ForceTerms ft;
  ComputeForces(p, opt, Y, q, true, true, &ft);  // warm-up outside the counted region
  g_mallocs = 0;
  g_counting = true;
  for (int k = 0; k < 100; ++k) {
    ComputeForces(p, opt, Y, q, true, true, &ft);
    const Vector6d F = ft.attractive + ft.visibility + ft.joints;
    Y += 1e-4 * F / F.norm();
  }
  g_counting = false;
  EXPECT_GT(ft.V_s, 0.0);
  EXPECT_GT(ft.V_q, 0.0);
  EXPECT_EQ(g_mallocs.load(), 0);
}

TEST(NoHeap, UnknownTargetStep) {
  const Scenario sc = testing_util::LoadPaperScenario("unknown_planar_correct");
  std::string e;
  const PlanningProblem p = MakeProblem(sc, &e);
  ASSERT_TRUE(e.empty()) << e;
  ScaledScene scene;
  ASSERT_TRUE(MakeProblemScene(p, &scene, &e)) << e;
  PotentialFieldOptions opt;
  opt.alpha_px = 200.0;  // the visibility force active on every feature
  Vector6d Y = PoseToY(p.initial_scaled);
  ForceTerms ft;
  ComputeForces(p, opt, Y, p.q_initial, true, false, &ft, &scene);
  g_mallocs = 0;
  g_counting = true;
  for (int k = 0; k < 100; ++k) {
    ComputeForces(p, opt, Y, p.q_initial, true, false, &ft, &scene);
    const Vector6d F = ft.attractive + ft.visibility;
    Y += 1e-4 * F / F.norm();
  }
  g_counting = false;
  EXPECT_GT(ft.V_s, 0.0);
  EXPECT_EQ(g_mallocs.load(), 0);
}

// A whole potential-field plan allocates a fixed number of blocks (its recorded vectors, reserved once for about
// n_poses, and its message), none per pose: twice as many poses cost no more allocations. Both plans go through
// the same planner instance after a warm-up plan.
TEST(NoHeap, PotentialFieldPlanAllocatesNothingPerPose) {
  const Scenario sc = testing_util::LoadPaperScenario("known_planar");
  const PlanningProblem p = MakeProblem(sc);
  std::string e;
  long counts[2] = {0, 0};
  size_t poses[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    Options o = sc.planner_options;
    o.Set("n_poses", k == 0 ? "500" : "1000");
    auto planner = BuiltinRegistry().Create("potential_field", o, &e);
    ASSERT_NE(planner, nullptr) << e;
    ASSERT_TRUE(planner->Solve(p, Termination{}).IsSolutionUsable());  // warm-up
    g_mallocs = 0;
    g_counting = true;
    PlanResult r = planner->Solve(p, Termination{});
    g_counting = false;
    ASSERT_TRUE(r.IsSolutionUsable()) << r.message;
    counts[k] = g_mallocs.load();
    poses[k] = r.poses_Y.size();
    // Reserved for about the poses it records, not for the iteration limit (20 n_poses): a plan that touches
    // megabytes it never uses pays for them in page faults.
    EXPECT_LE(r.image_px.capacity(), 2 * r.image_px.size());
    EXPECT_LE(r.depths.capacity(), 2 * r.depths.size());
    EXPECT_LE(r.poses_Y.capacity(), 2 * r.poses_Y.size());
  }
  ASSERT_GT(poses[1], poses[0] + 400);
  EXPECT_EQ(counts[1], counts[0]) << poses[0] << " vs " << poses[1] << " poses";
  EXPECT_LE(counts[0], 16);  // 7 recorded vectors and a few strings, not one per pose
}

// The closed loop of a tracking run allocates a fixed number of blocks (its record, reserved once for the run
// it expects: the reference and a little settling), none per control period: a reference twice as long costs no
// more allocations. Free-flying camera, no noise; a warm-up run first.
TEST(NoHeap, ClosedLoopAllocatesNothingPerStep) {
  const Scenario sc = testing_util::LoadPaperScenario("known_planar");
  const PlanningProblem p = MakeProblem(sc);
  std::string e;
  long counts[2] = {0, 0};
  size_t steps[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    Options o = sc.planner_options;
    o.Set("n_poses", k == 0 ? "500" : "1000");
    auto planner = BuiltinRegistry().Create("potential_field", o, &e);
    ASSERT_NE(planner, nullptr) << e;
    const PlanResult plan = planner->Solve(p, Termination{});
    ASSERT_TRUE(plan.IsSolutionUsable()) << plan.message;
    ReferenceTrajectory ref;
    ASSERT_TRUE(BuildReference(plan, sc.control.period_s, &ref, &e)) << e;
    ControllerSetup cs;
    cs.camera = sc.camera_estimated;
    cs.gain = sc.control.gain;
    cs.reference = &ref;
    SimSetup sim;
    sim.camera_true = sc.camera_true;
    sim.points_target = sc.points_target;
    sim.desired_T_target = sc.desired_T_target;
    sim.desired_T_initial = sc.desired_T_initial;
    sim.desired_image_px = p.desired_image_px;
    sim.control = sc.control;
    sim.stop = sc.stop;
    sim.settle_after_s = ref.duration_s();
    sim.time_limit_s = ref.duration_s() + 10.0;
    Controller warm(cs);
    ASSERT_EQ(Simulate(sim, &warm).status, Status::kSuccess);
    Controller c(cs);
    g_mallocs = 0;
    g_counting = true;
    const RunRecord rec = Simulate(sim, &c);
    g_counting = false;
    ASSERT_EQ(rec.status, Status::kSuccess) << rec.message;
    counts[k] = g_mallocs.load();
    steps[k] = rec.t_s.size();
    EXPECT_LE(rec.s_px.capacity(), 2 * rec.s_px.size());
  }
  ASSERT_GT(steps[1], steps[0] + 300);
  EXPECT_EQ(counts[1], counts[0]) << steps[0] << " vs " << steps[1] << " steps";
  EXPECT_LE(counts[0], 12);  // the 6 recorded vectors, the captures and the message, not one per step
}

// A worker that keeps one RunOutput for its runs (pipeline/run.h) refills the closed loop's record and the
// reference splines in their storage: a second run allocates none of them (the plan's few vectors remain), and
// gives the same results as a run into a fresh RunOutput.
TEST(NoHeap, WarmRunReusesItsRecordAndReference) {
  const Scenario sc = testing_util::LoadPaperScenario("known_planar");
  std::string e;
  auto counted_run = [&](RunOutput* out) {
    g_mallocs = 0;
    g_counting = true;
    const bool ok = RunScenario(sc, BuiltinRegistry(), "", out, &e);
    g_counting = false;
    EXPECT_TRUE(ok) << e;
    return g_mallocs.load();
  };
  RunOutput warm, fresh;
  counted_run(&warm);
  const long warm_count = counted_run(&warm);
  const long fresh_count = counted_run(&fresh);
  ASSERT_EQ(warm.summary.status, Status::kSuccess) << warm.summary.message;
  ASSERT_EQ(fresh.summary.status, Status::kSuccess) << fresh.summary.message;
  // The record's six vectors, and the sample and second-derivative tables of the image and depth splines.
  EXPECT_LE(warm_count, fresh_count - 10) << warm_count << " vs " << fresh_count;
  ASSERT_EQ(warm.record.t_s.size(), fresh.record.t_s.size());
  for (size_t k = 0; k < warm.record.t_s.size(); ++k) {
    ASSERT_EQ(warm.record.s_px[k], fresh.record.s_px[k]) << k;
    ASSERT_EQ(warm.record.s_ref_px[k], fresh.record.s_ref_px[k]) << k;
    ASSERT_EQ(warm.record.twist[k], fresh.record.twist[k]) << k;
  }
  EXPECT_EQ(warm.summary.final_error_px, fresh.summary.final_error_px);
  EXPECT_EQ(warm.summary.reference_min_margin_px, fresh.summary.reference_min_margin_px);
}

// The closed loop into a record that already held as long a run allocates only its list of captured images.
TEST(NoHeap, ClosedLoopIntoAWarmRecordAllocatesOnlyItsCaptures) {
  const Scenario sc = testing_util::LoadPaperScenario("known_planar");
  const PlanningProblem p = MakeProblem(sc);
  std::string e;
  auto planner = BuiltinRegistry().Create("potential_field", sc.planner_options, &e);
  ASSERT_NE(planner, nullptr) << e;
  const PlanResult plan = planner->Solve(p, Termination{});
  ASSERT_TRUE(plan.IsSolutionUsable()) << plan.message;
  ReferenceTrajectory ref;
  ASSERT_TRUE(BuildReference(plan, sc.control.period_s, &ref, &e)) << e;
  ControllerSetup cs;
  cs.camera = sc.camera_estimated;
  cs.gain = sc.control.gain;
  cs.reference = &ref;
  SimSetup sim;
  sim.camera_true = sc.camera_true;
  sim.points_target = sc.points_target;
  sim.desired_T_target = sc.desired_T_target;
  sim.desired_T_initial = sc.desired_T_initial;
  sim.desired_image_px = p.desired_image_px;
  sim.control = sc.control;
  sim.stop = sc.stop;
  sim.settle_after_s = ref.duration_s();
  sim.time_limit_s = ref.duration_s() + 10.0;
  RunRecord rec;
  Controller first(cs);
  Simulate(sim, &first, &rec);
  ASSERT_EQ(rec.status, Status::kSuccess) << rec.message;
  const size_t steps = rec.t_s.size();
  Controller c(cs);
  g_mallocs = 0;
  g_counting = true;
  Simulate(sim, &c, &rec);
  g_counting = false;
  ASSERT_EQ(rec.status, Status::kSuccess) << rec.message;
  EXPECT_EQ(rec.t_s.size(), steps);
  EXPECT_EQ(g_mallocs.load(), 1);  // the captures (a vector of the loop)
}

TEST(NoHeap, TrackingControlStep) {
  const Scenario sc = testing_util::LoadPaperScenario("known_planar");
  const PlanningProblem p = MakeProblem(sc);
  std::string e;
  auto planner = BuiltinRegistry().Create("potential_field", sc.planner_options, &e);
  const PlanResult plan = planner->Solve(p, Termination{});
  ReferenceTrajectory ref;
  ASSERT_TRUE(BuildReference(plan, sc.control.period_s, &ref, &e)) << e;
  ControllerSetup cs;
  cs.camera = sc.camera_estimated;
  cs.reference = &ref;
  Controller c(cs);
  const ImageVec s = plan.image_px[10];
  const PointVec Z = plan.depths[10];
  Vector6d tw;
  g_mallocs = 0;
  g_counting = true;
  bool ok = true;
  for (int k = 0; k < 100; ++k) ok = ok && c.Compute(0.4 + 0.01 * k, s, Z, &tw);
  g_counting = false;
  EXPECT_TRUE(ok);
  EXPECT_EQ(g_mallocs.load(), 0);
}

// The classical law with the mean interaction matrix at exactly 90 deg about the optical axis (rank 4): the
// rank-revealing fallback of PseudoInverseSolve (QR, SVD of R) allocates nothing either.
TEST(NoHeap, IbvsMeanControlStepAtARankDeficientInteraction) {
  const Camera cam;
  Points3 X(3, 4);
  X << -0.1, 0.1, 0.1, -0.1, -0.1, -0.1, 0.1, 0.1, 1.0, 1.0, 1.0, 1.0;
  Pose rot;
  rot.R = Eigen::AngleAxisd(0.5 * M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  ControllerSetup cs;
  cs.camera = cam;
  cs.law = ControlLaw::kIbvsConstant;
  cs.interaction = InteractionAt::kMean;
  ASSERT_TRUE(ProjectPoints(cam, Pose{}, X, &cs.desired_image_px, &cs.desired_depth_m));
  ImageVec s;
  PointVec Z;
  ASSERT_TRUE(ProjectPoints(cam, rot, X, &s, &Z));
  Controller c(cs);
  Vector6d tw;
  ASSERT_TRUE(c.Compute(0.0, s, Z, &tw));  // warm-up outside the counted region
  g_mallocs = 0;
  g_counting = true;
  bool ok = true;
  for (int k = 0; k < 100; ++k) ok = ok && c.Compute(0.04 * k, s, Z, &tw);
  g_counting = false;
  EXPECT_TRUE(ok);
  EXPECT_GT(std::abs(tw(5)), 0.0);
  EXPECT_EQ(g_mallocs.load(), 0);
}

}  // namespace
}  // namespace vsplan
