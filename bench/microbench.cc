// Google Benchmark microbenchmarks of the planner's inner loop and of one tracking-control step.
// Run: build/vsplan_microbench [--benchmark_repetitions=10 --benchmark_report_aggregates_only=true]
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <iostream>

#include "core/control.h"
#include "core/interaction.h"
#include "pipeline/run.h"
#include "core/scenario.h"
#include "planners/potential_field/potential_field.h"

namespace vsplan {
namespace {

Scenario Load(const char* name) {
  Scenario sc;
  std::string error;
  const std::string path = std::string(VSPLAN_SOURCE_DIR) + "/bench/scenarios/paper/" + name + ".yaml";
  if (!LoadScenario(path, {}, &sc, &error)) {
    std::cerr << error << '\n';
    std::exit(2);
  }
  return sc;
}

// One potential-field step with n = 4 points and both potentials active: the forces (projection, L, M,
// barrier gradients, pseudo-inverses, robot Jacobian), the transition (1) and the joint path (10) exactly as
// the planner does them (the planner evaluates the robot Jacobian once per step: in the joint force at the
// new pose and in the joint step).
// The influence distances are widened so that both repulsions are non-zero at every pose.
// Argument: 0 the paper's pseudo-inverse forces, 1 `repulsion: gradient` (transposes).
void BM_PotentialFieldStep(benchmark::State& state) {
  const Scenario sc = Load("joint_limits");
  const PlanningProblem p = MakeProblem(sc);
  PotentialFieldOptions opt;
  opt.repulsion = state.range(0) == 1 ? Repulsion::kGradient : Repulsion::kPseudoInverse;
  opt.alpha_px = 200.0;
  opt.joint_influence = 0.45;
  const Vector6d Y0 = PoseToY(p.initial_in_desired);
  Vector6d Y = Y0;
  Joints q = p.q_initial;
  ForceTerms ft;
  const double eps = Y0.norm() / 500;
  long active = 0;
  for (auto _ : state) {
    ComputeForces(p, opt, Y, q, true, true, &ft);
    const Vector6d F = ft.attractive + ft.visibility + ft.joints;
    const Vector6d Yn = Y + eps * F / F.norm();
    Joints dq;
    JointStep(ft.J_q, Y, Yn - Y, opt.min_jacobian_ratio, &dq);
    benchmark::DoNotOptimize(dq);
    active += (ft.V_s > 0.0 && ft.V_q > 0.0);
    // Stay near the start so that every iteration does the same work.
    Y = Y0 + 1e-3 * (Yn - Y0);
    q = p.q_initial;
  }
  state.counters["both_active_fraction"] = double(active) / state.iterations();
}
BENCHMARK(BM_PotentialFieldStep)->ArgName("gradient")->Arg(0)->Arg(1);

// The pieces of one step (same problem and pose as BM_PotentialFieldStep), to see where its time goes.
struct StepPieces {
  Scenario sc;  // owns the robot that p.robot points to
  PlanningProblem p;
  PotentialFieldOptions opt;
  Vector6d Y;
  ForceTerms ft;
  StepPieces() : sc(Load("joint_limits")), p(MakeProblem(sc)) {
    opt.alpha_px = 200.0;
    opt.joint_influence = 0.45;
    Y = PoseToY(p.initial_in_desired);
    ComputeForces(p, opt, Y, p.q_initial, true, true, &ft);
  }
};
// Argument: 0 pseudo-inverse forces, 1 gradient forces.
void BM_PotentialFieldForces(benchmark::State& state) {
  StepPieces sp;
  sp.opt.repulsion = state.range(0) == 1 ? Repulsion::kGradient : Repulsion::kPseudoInverse;
  for (auto _ : state) {
    ComputeForces(sp.p, sp.opt, sp.Y, sp.p.q_initial, true, true, &sp.ft);
    benchmark::DoNotOptimize(sp.ft.visibility);
  }
}
BENCHMARK(BM_PotentialFieldForces)->ArgName("gradient")->Arg(0)->Arg(1);
void BM_PotentialFieldJointStep(benchmark::State& state) {
  StepPieces sp;
  const Vector6d dY = 1e-3 * sp.Y;
  Joints dq;
  for (auto _ : state) {
    JointStep(sp.ft.J_q, sp.Y, dY, sp.opt.min_jacobian_ratio, &dq);
    benchmark::DoNotOptimize(dq);
  }
}
BENCHMARK(BM_PotentialFieldJointStep);
void BM_PotentialFieldRobotJacobian(benchmark::State& state) {
  StepPieces sp;
  for (auto _ : state) benchmark::DoNotOptimize(sp.p.robot->CameraJacobian(sp.p.q_initial));
}
BENCHMARK(BM_PotentialFieldRobotJacobian);
// The 6 x 6 normal equations of the visibility force (4 points: 8 rows).
void BM_PotentialFieldNormalEquations(benchmark::State& state) {
  StepPieces sp;
  InteractionMat L;
  StackedInteraction(sp.p.camera, sp.ft.s_px, sp.ft.Z_m, &L);
  Vector6d x;
  for (auto _ : state) {
    NormalEquations ne;
    for (int r = 0; r < L.rows(); ++r) ne.Add(L.row(r), 0.1 * r);
    benchmark::DoNotOptimize(ne.Solve(&x));
    benchmark::DoNotOptimize(x);
  }
}
BENCHMARK(BM_PotentialFieldNormalEquations);

// A whole potential-field plan of a shipped scenario with its own planner options (for an unknown target the
// reconstruction from the two images is done once, outside the loop).
void PlanScenario(benchmark::State& state, const char* scenario) {
  const Scenario sc = Load(scenario);
  std::string e;
  const PlanningProblem p = MakeProblem(sc, &e);
  auto planner = BuiltinRegistry().Create("potential_field", sc.planner_options, &e);
  long poses = 0;
  for (auto _ : state) {
    const PlanResult r = planner->Solve(p, Termination{});
    poses = static_cast<long>(r.poses_Y.size());
    benchmark::DoNotOptimize(r.poses_Y.data());
  }
  state.counters["poses"] = poses;
}
// The paper's known planar case (500-pose step length; about 610 poses with repulsion).
void BM_PotentialFieldPlan500(benchmark::State& state) { PlanScenario(state, "known_planar"); }
BENCHMARK(BM_PotentialFieldPlan500)->Unit(benchmark::kMillisecond);
// unknown_planar_coarse as shipped (repulsion: gradient, the image by (22)-(24)).
void BM_PotentialFieldPlanUnknownCoarse(benchmark::State& state) { PlanScenario(state, "unknown_planar_coarse"); }
BENCHMARK(BM_PotentialFieldPlanUnknownCoarse)->Unit(benchmark::kMillisecond);

// One step of the tracking law: spline evaluation of s*(t), ds*/dt and Z*(t), Lhat, and the pseudo-inverse.
void BM_TrackingControlStep(benchmark::State& state) {
  const Scenario sc = Load("known_planar");
  const PlanningProblem p = MakeProblem(sc);
  std::string e;
  auto planner = BuiltinRegistry().Create("potential_field", sc.planner_options, &e);
  const PlanResult plan = planner->Solve(p, Termination{});
  ReferenceTrajectory ref;
  BuildReference(plan, sc.control.ReferencePeriod(), &ref, &e);
  ControllerSetup cs;
  cs.camera = sc.camera_estimated;
  cs.reference = &ref;
  Controller c(cs);
  const ImageVec s = plan.image_px[plan.image_px.size() / 2];
  const PointVec Z = plan.depths[plan.depths.size() / 2];
  Vector6d tw;
  double t = 0.0;
  for (auto _ : state) {
    c.Compute(t, s, Z, &tw);
    benchmark::DoNotOptimize(tw);
    t += 1e-4;
    if (t > ref.duration_s()) t = 0.0;
  }
}
BENCHMARK(BM_TrackingControlStep);

}  // namespace
}  // namespace vsplan

BENCHMARK_MAIN();
