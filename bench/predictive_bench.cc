// Google Benchmark of one control step of the visual predictive tracker (issue 15) against one step of the
// paper's feed-forward tracking law, on the plan of known_planar, at the same state (mid-reference, the image
// 2 px off the reference). Run: build/vsplan_predictive_bench [--benchmark_repetitions=10]
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <iostream>

#include "core/control.h"
#include "core/scenario.h"
#include "pipeline/run.h"
#include "planners/classic/predictive.h"

namespace vsplan {
namespace {

struct Fixture {
  Scenario sc;
  PlanResult plan;
  ReferenceTrajectory ref;
  double t_s = 0.0;
  ImageVec s;
  PointVec Z;
  Fixture() {
    std::string e;
    const std::string path = std::string(VSPLAN_SOURCE_DIR) + "/bench/scenarios/paper/known_planar.yaml";
    if (!LoadScenario(path, {}, &sc, &e)) {
      std::cerr << e << '\n';
      std::exit(2);
    }
    auto planner = BuiltinRegistry().Create(sc.planner, sc.planner_options, &e);
    const PlanningProblem p = MakeProblem(sc, &e);
    plan = planner->Solve(p, Termination{});
    if (!BuildReference(plan, sc.control.ReferencePeriod(), &ref, &e)) {
      std::cerr << e << '\n';
      std::exit(2);
    }
    t_s = 0.5 * ref.duration_s();
    ref.Evaluate(t_s, &s, nullptr, &Z);
    s.array() += 2.0;
  }
};

const Fixture& Fix() {
  static const Fixture f;
  return f;
}

void BM_FeedForwardTrackingStep(benchmark::State& state) {
  const Fixture& f = Fix();
  ControllerSetup cs;
  cs.camera = f.sc.camera_estimated;
  cs.gain = f.sc.control.gain;
  cs.reference = &f.ref;
  Controller c(cs);
  Vector6d v;
  for (auto _ : state) {
    c.Compute(f.t_s, f.s, f.Z, &v);
    benchmark::DoNotOptimize(v);
  }
}
BENCHMARK(BM_FeedForwardTrackingStep);

// One period of the predictive tracker: the horizon's problem and one warm-started SLSQP solve. Each iteration
// is a fresh period at the same state (the warm start is the previous iteration's solution, as in the loop).
void BM_PredictiveTrackingStep(benchmark::State& state) {
  const Fixture& f = Fix();
  PredictiveOptions o;
  o.horizon = static_cast<int>(state.range(0));
  o.period_s = f.sc.control.period_s;
  PredictiveTracker tr(f.sc.camera_estimated, &f.ref, o);
  Vector6d v;
  double evaluations = 0.0;
  for (auto _ : state) {
    tr.Compute(f.t_s, f.s, &v);
    evaluations += tr.last_evaluations();
    benchmark::DoNotOptimize(v);
  }
  state.counters["evaluations"] = benchmark::Counter(evaluations, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_PredictiveTrackingStep)->ArgName("horizon")->Arg(5)->Arg(10);

}  // namespace
}  // namespace vsplan

BENCHMARK_MAIN();
