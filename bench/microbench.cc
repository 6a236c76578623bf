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
#include "bench/step_fixture.h"

namespace vsplan {
namespace {

using bench_fixture::Load;

// One potential-field step with n = 4 points (bench/step_fixture.h): the forces, the transition (1) and, with
// an arm, the joint path (10) exactly as the planner does them. The influence distances are widened so that
// both repulsions are non-zero at every pose.
// Arguments: repulsion 0 the paper's pseudo-inverse forces, 1 `repulsion: gradient`, 2 `gradient_visibility`;
// arm 0 without the robot (visibility force only), 1 with it.
void BM_PotentialFieldStep(benchmark::State& state) {
  bench_fixture::StepFixture fx(static_cast<int>(state.range(0)), state.range(1) == 1);
  long active = 0;
  for (auto _ : state) {
    active += fx.Step();
    benchmark::DoNotOptimize(fx.ft.visibility);
  }
  benchmark::DoNotOptimize(fx.sink());
  state.counters["both_active_fraction"] = double(active) / state.iterations();
}
BENCHMARK(BM_PotentialFieldStep)->ArgNames({"repulsion", "arm"})->ArgsProduct({{0, 1, 2}, {0, 1}});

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
    Y = PoseToY(p.desired_T_initial);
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
// The potential-field step's own Jacobian (RobotModel::StepJacobian, with the wrist centre its block factor needs).
void BM_PotentialFieldStepJacobian(benchmark::State& state) {
  StepPieces sp;
  Matrix6d J;
  Eigen::Vector3d wrist_to_camera;
  for (auto _ : state) {
    sp.p.robot->StepJacobian(sp.p.q_initial, &J, &wrist_to_camera);
    benchmark::DoNotOptimize(J);
    benchmark::DoNotOptimize(wrist_to_camera);
  }
}
BENCHMARK(BM_PotentialFieldStepJacobian);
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

// Plan + reference spline + closed loop + metrics of the paper's known planar case (610 poses), the work of
// one `vsplan run` after the scenario is read, in a warm process (the cold figure, the first run in a fresh
// process, is `vsplan_perf_probe cold_run`).
void BM_RunKnownPlanar(benchmark::State& state) {
  const Scenario sc = Load("known_planar");
  long steps = 0;
  for (auto _ : state) {
    RunOutput out;
    std::string e;
    if (!RunScenario(sc, BuiltinRegistry(), "", &out, &e)) {
      state.SkipWithError(e.c_str());
      break;
    }
    steps = static_cast<long>(out.record.t_s.size());
    benchmark::DoNotOptimize(out.summary);
  }
  state.counters["loop_steps"] = steps;
}
BENCHMARK(BM_RunKnownPlanar)->Unit(benchmark::kMillisecond);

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

// Issue 13 (warm): appended here to keep clear of the step benchmarks above.
namespace vsplan {
namespace {

// BM_RunKnownPlanar with one RunOutput for every run, as a worker that runs many scenarios keeps it
// (pipeline/run.h): the closed loop's record and the reference splines are refilled in their storage.
void BM_RunKnownPlanarWorkspace(benchmark::State& state) {
  const Scenario sc = Load("known_planar");
  RunOutput out;
  long steps = 0;
  for (auto _ : state) {
    std::string e;
    if (!RunScenario(sc, BuiltinRegistry(), "", &out, &e)) {
      state.SkipWithError(e.c_str());
      break;
    }
    steps = static_cast<long>(out.record.t_s.size());
    benchmark::DoNotOptimize(out.summary);
  }
  state.counters["loop_steps"] = steps;
}
BENCHMARK(BM_RunKnownPlanarWorkspace)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vsplan
