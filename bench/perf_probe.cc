// Fixed amounts of work for instruction counts and cold-process timings (docs/performance.md):
//   vsplan_perf_probe steps REPULSION ARM N   N potential-field steps (bench/step_fixture.h); under
//                                             callgrind, instructions per step = (Ir(2N) - Ir(N)) / N
//   vsplan_perf_probe plans N                 N plans of known_planar (BM_PotentialFieldPlan500's work)
//   vsplan_perf_probe runs N                  N runs of known_planar (BM_RunKnownPlanar's work: plan, spline,
//                                             closed loop, metrics)
//   vsplan_perf_probe warm_runs N             the same with one RunOutput for every run (its buffers reused,
//                                             BM_RunKnownPlanarWorkspace's work); both print the page faults
//                                             per run after the first (getrusage)
//   vsplan_perf_probe cold_plan               thread CPU time of the first plan of known_planar in this process
//   vsplan_perf_probe cold_run                thread CPU time of the first run (plan + spline + closed loop +
//                                             metrics) of known_planar in this process
#include <sys/resource.h>
#include <time.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "bench/step_fixture.h"

namespace vsplan {
namespace {

double ThreadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

long MinorFaults() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_minflt;
}

int Usage() {
  std::fprintf(stderr, "usage: vsplan_perf_probe steps REPULSION(0-2) ARM(0|1) N | plans N | runs N | warm_runs N | cold_plan | cold_run\n");
  return 2;
}

int Main(int argc, char** argv) {
  if (argc < 2) return Usage();
  const std::string what = argv[1];
  if (what == "steps" && argc == 5) {
    bench_fixture::StepFixture fx(std::atoi(argv[2]), std::atoi(argv[3]) == 1);
    const long n = std::atol(argv[4]);
    long active = 0;
    for (long k = 0; k < n; ++k) active += fx.Step();
    std::printf("%ld steps, %ld with both potentials active, sink %.17g\n", n, active, fx.sink());
    return 0;
  }
  if (what == "plans" && argc == 3) {
    const Scenario sc = bench_fixture::Load("known_planar");
    std::string e;
    const PlanningProblem p = MakeProblem(sc, &e);
    auto planner = BuiltinRegistry().Create("potential_field", sc.planner_options, &e);
    const long n = std::atol(argv[2]);
    size_t poses = 0;
    for (long k = 0; k < n; ++k) poses += planner->Solve(p, Termination{}).poses_Y.size();
    std::printf("%ld plans, %zu poses\n", n, poses);
    return 0;
  }
  if ((what == "runs" || what == "warm_runs") && argc == 3) {
    const Scenario sc = bench_fixture::Load("known_planar");
    const long n = std::atol(argv[2]);
    size_t steps = 0;
    long faults_after_first = 0;
    RunOutput kept;
    for (long k = 0; k < n; ++k) {
      RunOutput fresh;
      RunOutput& out = what == "runs" ? fresh : kept;
      std::string e;
      if (!RunScenario(sc, BuiltinRegistry(), "", &out, &e)) {
        std::fprintf(stderr, "%s\n", e.c_str());
        return 1;
      }
      steps += out.record.t_s.size();
      if (k == 0) faults_after_first = -MinorFaults();
    }
    faults_after_first += MinorFaults();
    std::printf("%ld runs, %zu loop steps, %.1f page faults per run after the first\n", n, steps,
                n > 1 ? static_cast<double>(faults_after_first) / static_cast<double>(n - 1) : 0.0);
    return 0;
  }
  if (what == "cold_plan" && argc == 2) {
    const Scenario sc = bench_fixture::Load("known_planar");
    std::string e;
    const PlanningProblem p = MakeProblem(sc, &e);
    auto planner = BuiltinRegistry().Create("potential_field", sc.planner_options, &e);
    const double t0 = ThreadCpuMs();
    const size_t poses = planner->Solve(p, Termination{}).poses_Y.size();
    std::printf("first_plan_cpu_ms %.4f poses %zu\n", ThreadCpuMs() - t0, poses);
    return 0;
  }
  if (what == "cold_run" && argc == 2) {
    const Scenario sc = bench_fixture::Load("known_planar");
    std::string e;
    RunOutput out;
    long faults = -MinorFaults();
    const double t0 = ThreadCpuMs();
    const bool ok = RunScenario(sc, BuiltinRegistry(), "", &out, &e);
    const double run_ms = ThreadCpuMs() - t0;
    faults += MinorFaults();
    if (!ok) {
      std::fprintf(stderr, "%s\n", e.c_str());
      return 1;
    }
    std::printf("first_run_cpu_ms %.4f poses %zu loop_steps %zu page_faults %ld\n", run_ms, out.plan.poses_Y.size(),
                out.record.t_s.size(), faults);
    return 0;
  }
  return Usage();
}

}  // namespace
}  // namespace vsplan

int main(int argc, char** argv) { return vsplan::Main(argc, argv); }
