// The classical IBVS control step of vsplan against ViSP 3.5's vpServo::computeControlLaw, same inputs, same
// process (bench/visp_compare.h). Built only where ViSP is installed (docs/performance.md).
// Run: build/vsplan_visp_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
// Each benchmark first checks that the two twists agree (relative difference <= 1e-9), and fails otherwise.
#include <benchmark/benchmark.h>

#include <string>

#include "bench/step_fixture.h"
#include "bench/visp_compare.h"

namespace vsplan {
namespace {

// known_planar, halfway from the initial to the desired pose, gain 0.5.
constexpr double kFraction = 0.5;
constexpr double kGain = 0.5;
constexpr double kAgreement = 1e-9;

bool Prepare(benchmark::State& state, visp_compare::Inputs* in) {
  std::string e;
  if (!visp_compare::MakeInputs(bench_fixture::Load("known_planar"), kFraction, kGain, in, &e)) {
    state.SkipWithError(e.c_str());
    return false;
  }
  visp_compare::VsplanStep ours(*in);
  visp_compare::VispStep visp(*in);
  Vector6d tw;
  vpColVector v;
  visp.Compute(in->s_px, in->Z_m, &v);
  const double d = ours.Compute(in->s_px, in->Z_m, &tw) ? visp_compare::RelativeDifference(tw, v) : 1.0;
  state.counters["relative_difference"] = d;
  if (!(d <= kAgreement)) {
    state.SkipWithError("vsplan's and ViSP's twists differ");
    return false;
  }
  return true;
}

void BM_IbvsControlStepVsplan(benchmark::State& state) {
  visp_compare::Inputs in;
  if (!Prepare(state, &in)) return;
  visp_compare::VsplanStep step(in);
  Vector6d tw;
  for (auto _ : state) {
    benchmark::DoNotOptimize(step.Compute(in.s_px, in.Z_m, &tw));
    benchmark::DoNotOptimize(tw);
  }
}
BENCHMARK(BM_IbvsControlStepVsplan);

void BM_IbvsControlStepVisp(benchmark::State& state) {
  visp_compare::Inputs in;
  if (!Prepare(state, &in)) return;
  visp_compare::VispStep step(in);
  vpColVector v;
  for (auto _ : state) {
    step.Compute(in.s_px, in.Z_m, &v);
    benchmark::DoNotOptimize(v.data);
  }
}
BENCHMARK(BM_IbvsControlStepVisp);

}  // namespace
}  // namespace vsplan

BENCHMARK_MAIN();
