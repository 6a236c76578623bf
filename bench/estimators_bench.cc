// Google Benchmark microbenchmarks of the estimators: each linear (OpenCV) step and each Ceres refinement
// separately, on fixed synthetic data (skewed camera, seeded 0.5 px noise so that the refinement has work).
// Run: build/vsplan_estimators_bench [--benchmark_repetitions=5 --benchmark_report_aggregates_only=true]
#include <benchmark/benchmark.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "core/camera.h"
#include "core/geometry.h"
#include "core/scenario.h"
#include "estimators/homography.h"
#include "estimators/pose.h"
#include "estimators/reconstruction.h"

namespace vsplan {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct Data {
  Camera cam;
  Points3 X_o;
  Pose dTo;   // target in the desired camera
  Pose kInD;  // current camera in the desired camera
  ImageVec s_des, s_cur;
};

// The target 0.6 m in front of the desired camera (tilted 10 deg), the current camera displaced by
// (0.25, -0.15, -0.1) m and rotated by (10, -15, 30) deg in F*; both images with seeded 0.5 px noise.
Data Make(const Points3& X_o) {
  Data d;
  d.cam.au = 820.0;
  d.cam.av = 790.0;
  d.cam.auv = 4.5;
  d.cam.u0 = 330.0;
  d.cam.v0 = 235.0;
  d.X_o = X_o;
  d.dTo = Pose::FromThetaU(Eigen::Vector3d(0.02, -0.01, 0.6), Eigen::Vector3d(10.0, 0.0, 5.0) * kDeg);
  d.kInD = Pose::FromThetaU(Eigen::Vector3d(0.25, -0.15, -0.1), Eigen::Vector3d(10.0, -15.0, 30.0) * kDeg);
  if (!ProjectPoints(d.cam, d.dTo, X_o, &d.s_des, nullptr) ||
      !ProjectPoints(d.cam, d.kInD.Inverse() * d.dTo, X_o, &d.s_cur, nullptr)) {
    std::fprintf(stderr, "bench data: a point is behind a camera\n");
    std::exit(2);
  }
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 0.5);
  for (int i = 0; i < d.s_des.size(); ++i) d.s_des(i) += g(rng);
  for (int i = 0; i < d.s_cur.size(); ++i) d.s_cur(i) += g(rng);
  return d;
}

const Data& Planar4() {
  static const Data d = Make(PlanarFourPoints(0.2));
  return d;
}
const Data& Nine() {
  static const Data d = Make(ThreePlanesNinePoints(0.25));
  return d;
}
constexpr std::array<int, 3> kPlaneA = {0, 1, 2};  // plane A (Z = 0) of ThreePlanesNinePoints

void Check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "%s failed\n", what);
    std::exit(2);
  }
}

// ---- pose ----

void PoseLinear(benchmark::State& state, const Data& d) {
  PoseOptions opt;
  opt.refine = false;
  PoseEstimate e;
  for (auto _ : state) {
    Check(EstimatePose(d.cam, d.X_o, d.s_cur, opt, &e), "EstimatePose (linear)");
    benchmark::DoNotOptimize(e.cTo.t.data());
  }
}
// RefinePose from the linear estimate (one start; EstimatePose also refines the second IPPE solution).
void PoseRefine(benchmark::State& state, const Data& d) {
  PoseOptions lin;
  lin.refine = false;
  PoseEstimate start, e;
  Check(EstimatePose(d.cam, d.X_o, d.s_cur, lin, &start), "EstimatePose (linear)");
  for (auto _ : state) {
    Check(RefinePose(d.cam, d.X_o, d.s_cur, PoseOptions{}, start.cTo, &e), "RefinePose");
    benchmark::DoNotOptimize(e.cTo.t.data());
  }
  state.counters["iterations"] = e.iterations;
}
void PoseFull(benchmark::State& state, const Data& d) {
  PoseEstimate e;
  for (auto _ : state) {
    Check(EstimatePose(d.cam, d.X_o, d.s_cur, PoseOptions{}, &e), "EstimatePose");
    benchmark::DoNotOptimize(e.cTo.t.data());
  }
  state.counters["iterations"] = e.iterations;
}
void BM_PoseLinear_Planar4(benchmark::State& s) { PoseLinear(s, Planar4()); }
void BM_PoseRefine_Planar4(benchmark::State& s) { PoseRefine(s, Planar4()); }
void BM_PoseFull_Planar4(benchmark::State& s) { PoseFull(s, Planar4()); }
void BM_PoseLinear_Nine(benchmark::State& s) { PoseLinear(s, Nine()); }
void BM_PoseRefine_Nine(benchmark::State& s) { PoseRefine(s, Nine()); }
void BM_PoseFull_Nine(benchmark::State& s) { PoseFull(s, Nine()); }
BENCHMARK(BM_PoseLinear_Planar4);
BENCHMARK(BM_PoseRefine_Planar4);
BENCHMARK(BM_PoseFull_Planar4);
BENCHMARK(BM_PoseLinear_Nine);
BENCHMARK(BM_PoseRefine_Nine);
BENCHMARK(BM_PoseFull_Nine);

// ---- homography, 4 points ----

void BM_HomographyLinear_4(benchmark::State& state) {
  const Data& d = Planar4();
  HomographyOptions opt;
  opt.refine = false;
  HomographyEstimate h;
  for (auto _ : state) {
    Check(EstimateHomography(d.cam, d.s_cur, d.s_des, opt, &h), "EstimateHomography (linear)");
    benchmark::DoNotOptimize(h.G.data());
  }
}
void BM_HomographyRefine_4(benchmark::State& state) {
  const Data& d = Planar4();
  HomographyOptions lin;
  lin.refine = false;
  HomographyEstimate start, h;
  Check(EstimateHomography(d.cam, d.s_cur, d.s_des, lin, &start), "EstimateHomography (linear)");
  for (auto _ : state) {
    Check(RefineHomography(d.cam, d.s_cur, d.s_des, HomographyOptions{}, start.G, &h), "RefineHomography");
    benchmark::DoNotOptimize(h.G.data());
  }
  state.counters["iterations"] = h.iterations;
}
void BM_DecomposeHomography_4(benchmark::State& state) {
  const Data& d = Planar4();
  HomographyEstimate h;
  Check(EstimateHomography(d.cam, d.s_cur, d.s_des, HomographyOptions{}, &h), "EstimateHomography");
  HomographyDecomposition dec;
  for (auto _ : state) {
    Check(DecomposeHomography(d.cam, h.G, d.s_cur, d.s_des, &dec), "DecomposeHomography");
    benchmark::DoNotOptimize(dec.R.data());
  }
}
BENCHMARK(BM_HomographyLinear_4);
BENCHMARK(BM_HomographyRefine_4);
BENCHMARK(BM_DecomposeHomography_4);

// ---- fundamental-matrix route, 9 points ----

void BM_FundamentalLinear_Nine(benchmark::State& state) {
  const Data& d = Nine();
  HomographyOptions opt;
  opt.refine = false;
  FundamentalHomographyEstimate f;
  for (auto _ : state) {
    Check(EstimatePlaneHomographyFromFundamental(d.cam, d.s_cur, d.s_des, kPlaneA, opt, &f), "fundamental (linear)");
    benchmark::DoNotOptimize(f.G.data());
  }
}
void BM_FundamentalRefine_Nine(benchmark::State& state) {
  const Data& d = Nine();
  HomographyOptions lin;
  lin.refine = false;
  FundamentalHomographyEstimate start, f;
  Check(EstimatePlaneHomographyFromFundamental(d.cam, d.s_cur, d.s_des, kPlaneA, lin, &start), "fundamental (linear)");
  for (auto _ : state) {
    Check(RefinePlaneHomographyFromFundamental(d.cam, d.s_cur, d.s_des, kPlaneA, HomographyOptions{}, start.G,
                                               start.epipole_current, &f),
          "fundamental (refine)");
    benchmark::DoNotOptimize(f.G.data());
  }
  state.counters["iterations"] = f.iterations;
}
BENCHMARK(BM_FundamentalLinear_Nine);
BENCHMARK(BM_FundamentalRefine_Nine);

// ---- the planner's call: image (and rho) at a scaled pose, eq. (22)-(24), 9 points ----

void BM_PredictImage_Nine(benchmark::State& state) {
  const Data& d = Nine();
  // Exact reconstruction from the noiseless geometry: Pi = plane A (Z_o = 0) of the target.
  const Eigen::Vector3d n = d.dTo.R.col(2);
  const double dstar = n.dot(d.dTo.t);
  ImageVec s_des, s_cur;
  ProjectPoints(d.cam, d.dTo, d.X_o, &s_des, nullptr);
  ProjectPoints(d.cam, d.kInD.Inverse() * d.dTo, d.X_o, &s_cur, nullptr);
  PointVec ratios;
  Check(PlaneDistanceRatios(d.cam, d.kInD.R, d.kInD.t / dstar, n, s_cur, s_des, &ratios) == EstimateStatus::kOk,
        "PlaneDistanceRatios");
  ScaledScene scene;
  Check(MakeScaledScene(d.cam, n, s_des, ratios, &scene) == EstimateStatus::kOk, "MakeScaledScene");
  const Pose P = YToPose(0.5 * PoseToY(d.kInD));
  const Eigen::Vector3d td = P.t / dstar;
  ImageVec s;
  PointVec rho;
  for (auto _ : state) {
    benchmark::DoNotOptimize(PredictImage(scene, P.R, td, &s, &rho));
    benchmark::DoNotOptimize(s.data());
  }
}
BENCHMARK(BM_PredictImage_Nine);

}  // namespace
}  // namespace vsplan

BENCHMARK_MAIN();
