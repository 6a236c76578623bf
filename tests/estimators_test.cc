// Estimators of issue 3: pose (known target), homography (planar and via the fundamental matrix), the
// decomposition of the Euclidean homography and the scaled reconstruction of eq. (19)-(25).
// Ground truth is synthetic and seeded (std::mt19937_64 with fixed seeds); the camera has skew.
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <vector>

#include "core/camera.h"
#include "core/geometry.h"
#include "core/scenario.h"
#include "core/estimate_status.h"
#include "estimators/homography.h"
#include "estimators/pose.h"
#include "estimators/reconstruction.h"

#include "malloc_counter.h"

namespace vsplan {
namespace {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
// Scenes whose decomposition is checked against the truth: Pi more frontal to F* than the twin (MakeScene).
constexpr double kFrontal = 0.02;

Camera SkewedCamera() {
  Camera c;
  c.au = 820.0;
  c.av = 790.0;
  c.auv = 4.5;
  c.u0 = 330.0;
  c.v0 = 235.0;
  return c;
}

double U(std::mt19937_64& rng, double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }

Vec3 RandomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Vec3 v(g(rng), g(rng), g(rng));
  return v.normalized();
}

double RotationErrorRad(const Mat3& A, const Mat3& B) { return RotationToThetaU(A.transpose() * B).norm(); }

// A synthetic two-view scene: target points X_o, the desired camera F* (identity) seeing the target at
// *T_o, the current camera F_k at (R_k, t_k) in F*. The plane Pi is z_o = 0 of the target frame.
struct Scene {
  Camera cam = SkewedCamera();
  Pose dTo;   // X* = dTo X_o
  Pose kInD;  // X* = R_k X_k + t_k
  Points3 X_o;
  Vec3 n;  // Pi in F*: n^T X* = d
  double d = 0.0;
  ImageVec s_des, s_cur;
  PointVec Z_des, Z_cur;
  Pose cTo() const { return kInD.Inverse() * dTo; }
  Vec3 t_d() const { return kInD.t / d; }
};

// Camera centre C in F*, looking at c with a random roll and a small random perturbation.
Pose LookAt(std::mt19937_64& rng, const Vec3& C, const Vec3& c) {
  const Vec3 z = (c - C).normalized();
  Vec3 x = z.cross(RandomUnit(rng)).normalized();
  const Vec3 y = z.cross(x);
  Mat3 R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = z;
  R = R * ThetaUToRotation(RandomUnit(rng) * U(rng, 0.0, 5.0 * kDeg));
  return Pose{R, C};
}

bool InsideBroadImage(const Camera& cam, const ImageVec& s) { return cam.MinMarginPx(s) > -150.0; }

// The twin of the planar decomposition: H^T H = I - (n a^T + a n^T) with a = t_d - |t_d|^2 n / 2 (eq. 18), and
// the only other factorisation swaps the directions of n and a, so the twin normal is +-a/|a|.
Vec3 TwinNormal(const Vec3& td, const Vec3& n) { return (td - 0.5 * td.squaredNorm() * n).normalized(); }
// The default tie-break (largest n*_z) picks the truth iff this is > 0.
double FrontalMargin(const Vec3& td, const Vec3& n) { return n.z() - std::abs(TwinNormal(td, n).z()); }

// Fills the poses and images of sc for the model sc.X_o (centred near the origin). Retries until every point
// is in front of both cameras (Z > 0.1 m), projects near the image, F_k is on the front side of Pi and
// FrontalMargin >= min_frontal_margin (use it when the decomposition is checked against the truth).
void MakeScene(std::mt19937_64& rng, Scene* sc, double min_frontal_margin = -2.0) {
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const Vec3 axis_h = Vec3(U(rng, -1, 1), U(rng, -1, 1), 0.0).normalized();
    const Mat3 Rd =
        ThetaUToRotation(axis_h * U(rng, 0.0, 25.0 * kDeg)) * ThetaUToRotation(Vec3(0, 0, U(rng, -kPi, kPi)));
    sc->dTo = Pose{Rd, Vec3(U(rng, -0.05, 0.05), U(rng, -0.05, 0.05), U(rng, 0.5, 0.9))};
    sc->n = Rd.col(2);
    sc->d = sc->n.dot(sc->dTo.t);
    if (sc->d < 0.0) {
      sc->n = -sc->n;
      sc->d = -sc->d;
    }
    const Vec3 c = sc->dTo.t;
    const Vec3 u = Vec3(U(rng, -1.2, 1.2), U(rng, -1.2, 1.2), -1.0).normalized();
    sc->kInD = LookAt(rng, c + U(rng, 0.4, 1.0) * u, c);
    const bool ok_d = ProjectPoints(sc->cam, sc->dTo, sc->X_o, &sc->s_des, &sc->Z_des, 0.1);
    const bool ok_k = ProjectPoints(sc->cam, sc->cTo(), sc->X_o, &sc->s_cur, &sc->Z_cur, 0.1);
    if (ok_d && ok_k && InsideBroadImage(sc->cam, sc->s_des) && InsideBroadImage(sc->cam, sc->s_cur) &&
        1.0 - sc->n.dot(sc->t_d()) > 0.05 && FrontalMargin(sc->t_d(), sc->n) >= min_frontal_margin) {
      return;
    }
  }
  ADD_FAILURE() << "MakeScene: no valid configuration";
}

Points3 RandomPlanarPoints(std::mt19937_64& rng, int n) {
  Points3 X(3, n);
  for (int j = 0; j < n; ++j) X.col(j) = Vec3(U(rng, -0.15, 0.15), U(rng, -0.15, 0.15), 0.0);
  return X;
}

Points3 RandomBoxPoints(std::mt19937_64& rng, int n) {
  Points3 X(3, n);
  for (int j = 0; j < n; ++j) X.col(j) = Vec3(U(rng, -0.15, 0.15), U(rng, -0.15, 0.15), U(rng, -0.1, 0.1));
  return X;
}

// n_plane points on Pi (z_o = 0) followed by n_off points off it.
Points3 MixedPoints(std::mt19937_64& rng, int n_plane, int n_off) {
  Points3 X(3, n_plane + n_off);
  X.leftCols(n_plane) = RandomPlanarPoints(rng, n_plane);
  for (int j = 0; j < n_off; ++j) {
    const double z = U(rng, 0.03, 0.12) * (U(rng, 0, 1) < 0.5 ? -1.0 : 1.0);
    X.col(n_plane + j) = Vec3(U(rng, -0.15, 0.15), U(rng, -0.15, 0.15), z);
  }
  return X;
}

ImageVec AddNoise(std::mt19937_64& rng, const ImageVec& s, double sigma) {
  std::normal_distribution<double> g(0.0, sigma);
  ImageVec out = s;
  for (int i = 0; i < out.size(); ++i) out(i) += g(rng);
  return out;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// True pixel homography G (p_k ~ G p*) of Pi, eq. (22).
Mat3 TrueG(const Scene& sc) { return HomographyFromScaledPose(sc.cam, sc.kInD.R, sc.t_d(), sc.n); }

Mat3 UnitScale(const Mat3& G, const Mat3& ref) {
  const Mat3 U = G / G.norm();
  return U.cwiseProduct(ref).sum() < 0.0 ? Mat3(-U) : U;
}

// ---------------------------------------------------------------------------------------------------------------
// Eq. (17)-(18) checked before use: p_k ~ A (R_k^T - R_k^T t_dk n*^T) A^{-1} p* for the points of Pi, and the
// variants with R_k instead of R_k^T or a + sign are wrong.

TEST(EuclideanHomography, MatchesProjectionOfPlanePointsInBothCameras) {
  std::mt19937_64 rng(17);
  double worst = 0.0, best_wrong_transpose = 1e300, best_wrong_sign = 1e300;
  for (int c = 0; c < 100; ++c) {
    Scene sc;
    sc.X_o = RandomPlanarPoints(rng, 6);
    MakeScene(rng, &sc);
    const Mat3 A = sc.cam.K(), R = sc.kInD.R;
    const Vec3 td = sc.t_d();
    const Mat3 G = A * (R.transpose() - R.transpose() * td * sc.n.transpose()) * A.inverse();
    const Mat3 G_transpose = A * (R - R * td * sc.n.transpose()) * A.inverse();
    const Mat3 G_sign = A * (R.transpose() + R.transpose() * td * sc.n.transpose()) * A.inverse();
    auto err = [&](const Mat3& M) {
      double e = 0.0;
      for (int j = 0; j < 6; ++j) {
        const Vec3 q = M * Vec3(sc.s_des(2 * j), sc.s_des(2 * j + 1), 1.0);
        e = std::max(e, (q.head<2>() / q.z() - sc.s_cur.segment<2>(2 * j)).norm());
      }
      return e;
    };
    worst = std::max(worst, err(G));
    best_wrong_transpose = std::min(best_wrong_transpose, err(G_transpose));
    best_wrong_sign = std::min(best_wrong_sign, err(G_sign));
    // Z_k m_k = Z* H m*: the third component gives the depth ratio, positive.
    for (int j = 0; j < 6; ++j) {
      const Vec3 ms = A.inverse() * Vec3(sc.s_des(2 * j), sc.s_des(2 * j + 1), 1.0);
      const Vec3 q = (R.transpose() - R.transpose() * td * sc.n.transpose()) * ms;
      EXPECT_NEAR(q.z(), sc.Z_cur(j) / sc.Z_des(j), 1e-12);
    }
  }
  EXPECT_LT(worst, 1e-8);
  EXPECT_GT(best_wrong_transpose, 1e-3);
  EXPECT_GT(best_wrong_sign, 1e-3);
}

// ---------------------------------------------------------------------------------------------------------------
// Pose

double g_worst_pose_r = 0.0, g_worst_pose_t = 0.0;

void CheckPoseNoiseless(const Points3& X, std::mt19937_64& rng, int cases, bool expect_planar) {
  double worst_r = 0.0, worst_t = 0.0;
  for (int c = 0; c < cases; ++c) {
    Scene sc;
    sc.X_o = X;
    MakeScene(rng, &sc);
    PoseEstimate est;
    ASSERT_TRUE(EstimatePose(sc.cam, sc.X_o, sc.s_cur, PoseOptions{}, &est)) << est.message;
    EXPECT_EQ(est.planar, expect_planar);
    const Pose truth = sc.cTo();
    worst_r = std::max(worst_r, RotationErrorRad(est.cTo.R, truth.R));
    worst_t = std::max(worst_t, (est.cTo.t - truth.t).norm());
    EXPECT_LE(est.rms_px_refined, est.rms_px_linear * (1.0 + 1e-9) + 1e-12);
  }
  EXPECT_LT(worst_r, 1e-8);
  EXPECT_LT(worst_t, 1e-8);
  g_worst_pose_r = std::max(g_worst_pose_r, worst_r);
  g_worst_pose_t = std::max(g_worst_pose_t, worst_t);
}

TEST(Pose, NoiselessPlanarFourPoints) {
  std::mt19937_64 rng(101);
  g_worst_pose_r = g_worst_pose_t = 0.0;
  for (int k = 0; k < 20; ++k) CheckPoseNoiseless(RandomPlanarPoints(rng, 4), rng, 10, true);
  CheckPoseNoiseless(PlanarFourPoints(0.2), rng, 100, true);
  std::printf("  noiseless planar pose, 300 cases: worst rotation error %.2e rad, translation %.2e m\n", g_worst_pose_r,
              g_worst_pose_t);
}

TEST(Pose, NoiselessNonPlanar) {
  std::mt19937_64 rng(102);
  g_worst_pose_r = g_worst_pose_t = 0.0;
  for (int k = 0; k < 90; ++k) CheckPoseNoiseless(RandomBoxPoints(rng, 4 + k % 9), rng, 10, false);
  CheckPoseNoiseless(ThreePlanesNinePoints(0.25), rng, 100, false);
  std::printf(
      "  noiseless non-planar pose (4 to 12 points, and the 9-point target), 1000 cases: worst rotation "
      "error %.2e rad, translation %.2e m\n",
      g_worst_pose_r, g_worst_pose_t);
}

void PoseNoise(const char* name, std::mt19937_64& rng, bool planar, int n) {
  std::vector<double> lin, ref;
  int cases = 0;
  for (int c = 0; c < 150; ++c) {
    Scene sc;
    sc.X_o = planar ? RandomPlanarPoints(rng, n) : (n == 9 ? ThreePlanesNinePoints(0.25) : RandomBoxPoints(rng, n));
    MakeScene(rng, &sc);
    const ImageVec s = AddNoise(rng, sc.s_cur, 0.5);
    PoseOptions lin_opt;
    lin_opt.refine = false;
    PoseEstimate a, b;
    ASSERT_TRUE(EstimatePose(sc.cam, sc.X_o, s, lin_opt, &a)) << a.message;
    ASSERT_TRUE(EstimatePose(sc.cam, sc.X_o, s, PoseOptions{}, &b)) << b.message;
    // The refinement starts from the linear estimate and never leaves the reprojection error above it.
    ASSERT_LE(b.rms_px_refined, b.rms_px_linear * (1.0 + 1e-9)) << "case " << c;
    ASSERT_NEAR(a.rms_px_linear, b.rms_px_linear, 1e-12);
    lin.push_back(RotationErrorRad(a.cTo.R, sc.cTo().R) / kDeg);
    ref.push_back(RotationErrorRad(b.cTo.R, sc.cTo().R) / kDeg);
    ++cases;
  }
  EXPECT_GE(cases, 100);
  std::printf("  %s, 0.5 px noise, %d cases: median rotation error linear %.4f deg, refined %.4f deg\n", name, cases,
              Median(lin), Median(ref));
}

TEST(Pose, NoisyRefinementNeverWorseThanLinear) {
  std::mt19937_64 rng(103);
  PoseNoise("pose planar 4 points (IPPE start)", rng, true, 4);
  PoseNoise("pose 9 points three planes (SQPnP start)", rng, false, 9);
}

TEST(Pose, HuberLossRuns) {
  std::mt19937_64 rng(104);
  Scene sc;
  sc.X_o = RandomBoxPoints(rng, 10);
  MakeScene(rng, &sc);
  ImageVec s = AddNoise(rng, sc.s_cur, 0.5);
  s(0) += 40.0;  // one outlier
  PoseOptions opt;
  opt.huber_px = 1.0;
  PoseEstimate robust, plain;
  ASSERT_TRUE(EstimatePose(sc.cam, sc.X_o, s, opt, &robust)) << robust.message;
  ASSERT_TRUE(EstimatePose(sc.cam, sc.X_o, s, PoseOptions{}, &plain)) << plain.message;
  EXPECT_LT(RotationErrorRad(robust.cTo.R, sc.cTo().R), RotationErrorRad(plain.cTo.R, sc.cTo().R));
}

// ---------------------------------------------------------------------------------------------------------------
// Degenerate input: named status, never NaN.

void ExpectFinite(const PoseEstimate& e) {
  EXPECT_TRUE(e.cTo.R.allFinite() && e.cTo.t.allFinite());
  EXPECT_TRUE(std::isfinite(e.rms_px_linear) && std::isfinite(e.rms_px_refined));
  EXPECT_FALSE(e.message.empty());
}

TEST(PoseDegenerate, NamedStatuses) {
  std::mt19937_64 rng(105);
  Scene sc;
  sc.X_o = RandomBoxPoints(rng, 6);
  MakeScene(rng, &sc);
  PoseEstimate e;
  // 3 points
  EXPECT_FALSE(EstimatePose(sc.cam, sc.X_o.leftCols(3), sc.s_cur.head(6), PoseOptions{}, &e));
  EXPECT_EQ(e.status, EstimateStatus::kTooFewPoints);
  ExpectFinite(e);
  // collinear model points
  {
    Points3 L(3, 5);
    for (int j = 0; j < 5; ++j) L.col(j) = Vec3(0.05 * j - 0.1, 0.02 * j, 0.01 * j);
    ImageVec s;
    ProjectPoints(sc.cam, sc.cTo(), L, &s, nullptr);
    EXPECT_FALSE(EstimatePose(sc.cam, L, s, PoseOptions{}, &e));
    EXPECT_EQ(e.status, EstimateStatus::kCollinear);
    ExpectFinite(e);
  }
  // duplicated points: 4 points, 2 identical (3 distinct)
  {
    Points3 D = sc.X_o.leftCols(4);
    D.col(3) = D.col(1);
    ImageVec s;
    ProjectPoints(sc.cam, sc.cTo(), D, &s, nullptr);
    EXPECT_FALSE(EstimatePose(sc.cam, D, s, PoseOptions{}, &e));
    EXPECT_EQ(e.status, EstimateStatus::kRankDeficient);
    ExpectFinite(e);
  }
  // NaN in the image, NaN in the model
  {
    ImageVec s = sc.s_cur;
    s(3) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(EstimatePose(sc.cam, sc.X_o, s, PoseOptions{}, &e));
    EXPECT_EQ(e.status, EstimateStatus::kInvalidInput);
    ExpectFinite(e);
    Points3 X = sc.X_o;
    X(2, 1) = std::numeric_limits<double>::infinity();
    EXPECT_FALSE(EstimatePose(sc.cam, X, sc.s_cur, PoseOptions{}, &e));
    EXPECT_EQ(e.status, EstimateStatus::kInvalidInput);
    ExpectFinite(e);
  }
  // a point behind the camera: its pinhole image (X/Z, Y/Z with Z < 0) is consistent only with a pose that
  // leaves it behind.
  {
    Points3 X(3, 7);
    X << -0.1, 0.1, 0.1, -0.1, 0.0, 0.05, 0.3,  //
        -0.1, -0.1, 0.1, 0.1, 0.0, -0.05, 0.2,  //
        1.0, 1.1, 0.9, 1.05, 1.2, 0.95, -0.5;
    ImageVec s(14);
    for (int j = 0; j < 7; ++j) s.segment<2>(2 * j) = sc.cam.Project(X.col(j));
    EXPECT_FALSE(EstimatePose(sc.cam, X, s, PoseOptions{}, &e));
    EXPECT_EQ(e.status, EstimateStatus::kBehindCamera) << ToString(e.status) << ": " << e.message;
    ExpectFinite(e);
  }
  // invalid camera, mismatched sizes
  {
    Camera bad = sc.cam;
    bad.au = 0.0;
    EXPECT_FALSE(EstimatePose(bad, sc.X_o, sc.s_cur, PoseOptions{}, &e));
    EXPECT_EQ(e.status, EstimateStatus::kInvalidInput);
    EXPECT_FALSE(EstimatePose(sc.cam, sc.X_o, sc.s_cur.head(10), PoseOptions{}, &e));
    EXPECT_EQ(e.status, EstimateStatus::kInvalidInput);
  }
}

TEST(EstimateStatus, Names) {
  EXPECT_STREQ(ToString(EstimateStatus::kOk), "ok");
  EXPECT_STREQ(ToString(EstimateStatus::kTooFewPoints), "too_few_points");
  EXPECT_STREQ(ToString(EstimateStatus::kCollinear), "collinear");
  EXPECT_STREQ(ToString(EstimateStatus::kBehindCamera), "behind_camera");
  EXPECT_STREQ(ToString(EstimateStatus::kRankDeficient), "rank_deficient");
  EXPECT_STREQ(ToString(EstimateStatus::kNotConverged), "not_converged");
  EXPECT_STREQ(ToString(EstimateStatus::kInvalidInput), "invalid_input");
}

// ---------------------------------------------------------------------------------------------------------------
// Homography and its decomposition

TEST(Homography, NoiselessRecoversGAndTheDecompositionPicksTheTruth) {
  std::mt19937_64 rng(201);
  double worst_G = 0.0, worst_R = 0.0, worst_t = 0.0, worst_n = 0.0, worst_H_sv = 0.0;
  int ambiguous = 0;
  const int kCases = 300;
  for (int c = 0; c < kCases; ++c) {
    Scene sc;
    sc.X_o = RandomPlanarPoints(rng, 4 + c % 5);
    MakeScene(rng, &sc, kFrontal);
    HomographyEstimate h;
    ASSERT_TRUE(EstimateHomography(sc.cam, sc.s_cur, sc.s_des, HomographyOptions{}, &h)) << h.message;
    // G at the Euclidean scale equals (22) exactly, sign included.
    const Mat3 Gt = TrueG(sc);
    worst_G = std::max(worst_G, (h.G - Gt).norm() / Gt.norm());
    worst_H_sv = std::max(worst_H_sv, std::abs(Eigen::JacobiSVD<Mat3>(h.H).singularValues()(1) - 1.0));
    EXPECT_LE(h.transfer_rms_px_refined, h.transfer_rms_px_linear * (1.0 + 1e-9) + 1e-12);

    HomographyDecomposition dec;
    ASSERT_TRUE(DecomposeHomography(sc.cam, h.G, sc.s_cur, sc.s_des, &dec)) << dec.message;
    // The true candidate is among OpenCV's.
    int true_c = -1;
    for (int k = 0; k < dec.num_candidates; ++k) {
      const HomographyCandidate& cd = dec.candidates[k];
      if (RotationErrorRad(cd.R, sc.kInD.R) < 1e-6 && (cd.t_d - sc.t_d()).norm() < 1e-6 && (cd.n - sc.n).norm() < 1e-6)
        true_c = k;
    }
    ASSERT_GE(true_c, 0) << "case " << c;
    EXPECT_TRUE(dec.candidates[true_c].in_front);
    EXPECT_EQ(dec.selected, true_c) << "case " << c;
    worst_R = std::max(worst_R, RotationErrorRad(dec.R, sc.kInD.R));
    worst_t = std::max(worst_t, (dec.t_d - sc.t_d()).norm());
    worst_n = std::max(worst_n, (dec.n - sc.n).norm());
    if (dec.ambiguous) {
      ++ambiguous;
      // Every valid candidate reproduces G: the transfer error cannot separate them.
      for (int k = 0; k < dec.num_candidates; ++k) {
        if (dec.candidates[k].in_front) {
          EXPECT_NEAR(dec.candidates[k].transfer_rms_px, dec.candidates[true_c].transfer_rms_px, 1e-7);
        }
      }
    }
  }
  EXPECT_LT(worst_G, 1e-8);
  EXPECT_LT(worst_H_sv, 1e-12);
  EXPECT_LT(worst_R, 1e-8);
  EXPECT_LT(worst_t, 1e-8);
  EXPECT_LT(worst_n, 1e-8);
  std::printf(
      "  noiseless decomposition, %d cases: worst R %.2e rad, t/d %.2e, n %.2e; %d ambiguous "
      "(tie-broken by n*_z)\n",
      kCases, worst_R, worst_t, worst_n, ambiguous);
}

TEST(Homography, TwinNormalAndWhenTheDefaultPriorPicksTheTruth) {
  // Over generic scenes: every ambiguous case has exactly one other valid candidate, with normal
  // +-(t_d - |t_d|^2 n* / 2) normalised, and the default tie-break (largest n*_z) is right iff FrontalMargin > 0.
  std::mt19937_64 rng(207);
  int ambiguous = 0, twin_picked = 0, predicted = 0;
  double worst_twin = 0.0;
  for (int c = 0; c < 2000; ++c) {
    Scene sc;
    sc.X_o = RandomPlanarPoints(rng, 4);
    MakeScene(rng, &sc);
    HomographyDecomposition dec;
    ASSERT_TRUE(DecomposeHomography(sc.cam, TrueG(sc), sc.s_cur, sc.s_des, &dec)) << dec.message;
    const bool right = RotationErrorRad(dec.R, sc.kInD.R) < 1e-6;
    if (!dec.ambiguous) {
      EXPECT_TRUE(right);
      continue;
    }
    ++ambiguous;
    const Vec3 twin = TwinNormal(sc.t_d(), sc.n);
    int valid = 0;
    for (int k = 0; k < dec.num_candidates; ++k) {
      const HomographyCandidate& cd = dec.candidates[k];
      if (!cd.in_front || !(cd.n.z() > 0.0)) continue;
      ++valid;
      if ((cd.n - sc.n).norm() > 1e-6) {
        worst_twin = std::max(worst_twin, std::min((cd.n - twin).norm(), (cd.n + twin).norm()));
      }
    }
    EXPECT_EQ(valid, 2);
    const double margin = FrontalMargin(sc.t_d(), sc.n);
    if (std::abs(margin) > 1e-9) {
      EXPECT_EQ(right, margin > 0.0) << "case " << c << " margin " << margin;
    }
    twin_picked += right ? 0 : 1;
    predicted += margin > 0.0 ? 0 : 1;
  }
  EXPECT_LT(worst_twin, 1e-8);
  std::printf(
      "  2000 generic scenes: %d ambiguous, twin picked by the default prior in %d (predicted %d), twin "
      "normal formula error %.1e\n",
      ambiguous, twin_picked, predicted, worst_twin);
}

TEST(Homography, OpenCvDecompositionConventionIsConverted) {
  // One explicit case: the conversion R_k = R_cv^T, t_dk = -R_cv^T t_cv, n* = n_cv gives back the truth.
  std::mt19937_64 rng(202);
  Scene sc;
  sc.X_o = RandomPlanarPoints(rng, 5);
  MakeScene(rng, &sc);
  HomographyDecomposition dec;
  ASSERT_TRUE(DecomposeHomography(sc.cam, 3.7 * TrueG(sc), sc.s_cur, sc.s_des, &dec)) << dec.message;
  EXPECT_LT(RotationErrorRad(dec.R, sc.kInD.R), 1e-9);
  EXPECT_LT((dec.t_d - sc.t_d()).norm(), 1e-9);
  EXPECT_LT((dec.n - sc.n).norm(), 1e-9);
  // -G is the same homography: the sign is fixed by the depths.
  ASSERT_TRUE(DecomposeHomography(sc.cam, -TrueG(sc), sc.s_cur, sc.s_des, &dec)) << dec.message;
  EXPECT_LT(RotationErrorRad(dec.R, sc.kInD.R), 1e-9);
}

TEST(Homography, NormalPriorSelectsTheTwin) {
  // The twofold ambiguity is real: when both candidates are physically valid, the prior decides.
  std::mt19937_64 rng(203);
  int seen = 0;
  for (int c = 0; c < 50 && seen < 5; ++c) {
    Scene sc;
    sc.X_o = RandomPlanarPoints(rng, 4);
    MakeScene(rng, &sc);
    HomographyDecomposition dec;
    ASSERT_TRUE(DecomposeHomography(sc.cam, TrueG(sc), sc.s_cur, sc.s_des, &dec));
    if (!dec.ambiguous) continue;
    int twin = -1;
    for (int k = 0; k < dec.num_candidates; ++k)
      if (k != dec.selected && dec.candidates[k].in_front && dec.candidates[k].n.z() > 0.0) twin = k;
    ASSERT_GE(twin, 0);
    DecompositionOptions opt;
    opt.normal_prior = dec.candidates[twin].n;
    HomographyDecomposition dec2;
    ASSERT_TRUE(DecomposeHomography(sc.cam, TrueG(sc), sc.s_cur, sc.s_des, opt, &dec2));
    EXPECT_EQ(dec2.selected, twin);
    EXPECT_TRUE(dec2.ambiguous);
    ++seen;
  }
  EXPECT_GT(seen, 0);
}

// ---- Issue 26: the decomposition branch over seeded planar cases of the unknown_calibrated family's ranges ----

// A planar case as unknown_calibrated draws one (bench/generate.cc), with the wider ranges: the 640 x 480
// camera of the family, the square of 4 points (side 0.2 m) at 0.5-1 m in front of F*, its centre within a
// quarter of the image from the principal point, tilted up to 15 deg; F_i rotated by 0-180 deg about an axis
// within 30 deg of the optical axis and translated within a ball of 0.8 m; both images at least 20 px inside
// the image and every point at least 0.05 m in front. Redrawn until it is.
void MakeFamilyPlanarScene(std::mt19937_64& rng, Scene* sc) {
  sc->cam = Camera{};
  sc->cam.width_px = 640;
  sc->cam.height_px = 480;
  sc->cam.au = sc->cam.av = 800.0;
  sc->cam.auv = 0.0;
  sc->cam.u0 = 320.0;
  sc->cam.v0 = 240.0;
  sc->X_o = PlanarFourPoints(0.2);
  for (int attempt = 0; attempt < 100000; ++attempt) {
    const double Z = U(rng, 0.5, 1.0);
    const Eigen::Vector2d m = sc->cam.PixelToNormalised(
        Eigen::Vector2d(320.0 + U(rng, -0.25, 0.25) * 320.0, 240.0 + U(rng, -0.25, 0.25) * 240.0));
    sc->dTo = Pose{ThetaUToRotation(RandomUnit(rng) * U(rng, 0.0, 15.0 * kDeg)), Vec3(m.x() * Z, m.y() * Z, Z)};
    const double cos_a = U(rng, std::cos(30.0 * kDeg), 1.0), phi = U(rng, 0.0, 2.0 * kPi);
    const double sin_a = std::sqrt(1.0 - cos_a * cos_a);
    const Vec3 axis = (U(rng, 0, 1) < 0.5 ? 1.0 : -1.0) * Vec3(sin_a * std::cos(phi), sin_a * std::sin(phi), cos_a);
    Vec3 t;
    do {
      t = Vec3(U(rng, -1, 1), U(rng, -1, 1), U(rng, -1, 1));
    } while (t.squaredNorm() > 1.0);
    sc->kInD = Pose{ThetaUToRotation(axis * U(rng, 0.0, kPi)), 0.8 * t};
    sc->n = sc->dTo.R.col(2);
    sc->d = sc->n.dot(sc->dTo.t);
    if (sc->d < 0.0) {
      sc->n = -sc->n;
      sc->d = -sc->d;
    }
    if (ProjectPoints(sc->cam, sc->dTo, sc->X_o, &sc->s_des, &sc->Z_des, 0.05) &&
        ProjectPoints(sc->cam, sc->cTo(), sc->X_o, &sc->s_cur, &sc->Z_cur, 0.05) &&
        sc->cam.MinMarginPx(sc->s_des) >= 20.0 && sc->cam.MinMarginPx(sc->s_cur) >= 20.0) {
      return;
    }
  }
  ADD_FAILURE() << "MakeFamilyPlanarScene: no valid configuration";
}

// The cheirality test of DecomposeHomography (rule 1) derived: a point of Pi seen by F_k at Z_k m_k is
// X* = R_k Z_k m_k + t_k with n*^T X* = d*, so Z_k = d* (1 - n*^T t_dk) / (n*^T R_k m_k) (eq. 19); in OpenCV's
// convention (X_k = R_cv X* + t_cv, R_cv = R_k^T, t_cv = -R_k^T t_k) the numerator is d* (1 + n*^T R_cv^T t_cv / d*),
// the distance of F_k to Pi. Both are checked against the true depths of the point.
double CheiralityDepthError(const Scene& sc, const Vec3& m_k, double Z_true) {
  const Vec3 t_d = sc.t_d();
  const double ours = sc.d * (1.0 - sc.n.dot(t_d)) / sc.n.dot(sc.kInD.R * m_k);
  const Mat3 R_cv = sc.kInD.R.transpose();
  const Vec3 t_cv = -R_cv * sc.kInD.t;
  const double opencv = (sc.d + sc.n.dot(R_cv.transpose() * t_cv)) / (R_cv * sc.n).dot(m_k);
  return std::max(std::abs(ours - Z_true), std::abs(opencv - Z_true)) / Z_true;
}

// Every point in front of both cameras for the candidate (R, t_d, n*), computed from the points themselves: X* / d*
// = m* / (n*^T m*) on Pi (in front of F* iff its z > 0), then X_k / d* = R^T (X* / d* - t_d) (in front of F_k iff
// its z > 0), and the plane seen from the front by F* (n*_z > 0, rule 2).
bool PhysicallyValid(const Scene& sc, const HomographyCandidate& c) {
  if (!(c.n.z() > 0.0)) return false;
  for (int j = 0; j < sc.s_des.size() / 2; ++j) {
    const Eigen::Vector2d m = sc.cam.PixelToNormalised(sc.s_des.segment<2>(2 * j));
    const Vec3 X = Vec3(m.x(), m.y(), 1.0) / c.n.dot(Vec3(m.x(), m.y(), 1.0));
    if (!(X.z() > 0.0) || !((c.R.transpose() * (X - c.t_d)).z() > 0.0)) return false;
  }
  return true;
}

// With 4 coplanar points and exact data the only wrong branch left is the twofold ambiguity of a plane: two
// candidates with every point in front of both cameras, both with n*_z > 0, that reproduce G, hence both images,
// exactly; nothing in the two images separates them, and the normal prior (the most frontal plane for F*) decides.
// (Both cameras on the same side of Pi does not help: d_k / d* = 1 - n*^T t_dk = det H is the same for every
// candidate of one H.) Over 2000 seeded cases: the truth is always a candidate and passes rules 1-2; the
// decomposition says ambiguous exactly when two candidates pass an independent physical test (PhysicallyValid);
// every unambiguous case is right; every wrong branch (rotation error > 1 deg) is ambiguous, is the twin
// (normal +-(t_d - |t_d|^2 n* / 2) normalised) and predicts the measured initial image to 1e-6 px. Measured: 1896
// ambiguous, 84 wrong (4.2 %), up to 29 deg, all where the images cannot tell. Other tie-breaks tried on these
// ambiguous cases (right in): largest n*_z, the default, 1811; n_k_z of F_k 1726; min / sum of both 1751 / 1791;
// the lines of sight to the target 1809; the smaller rotation 918, translation 864. Checked to fail: without
// rule 1 (cheirality) the ambiguity is misreported in 104 cases; with the prior reversed, 1809 wrong.
TEST(Homography, DecompositionBranchOverSeededPlanarCases) {
  std::mt19937_64 rng(2601);
  const int kCases = 2000;
  int ambiguous = 0, wrong = 0, wrong_unambiguous = 0, wrong_visible = 0;
  double worst_depth = 0.0, worst_right_deg = 0.0, worst_wrong_deg = 0.0;
  for (int c = 0; c < kCases; ++c) {
    Scene sc;
    MakeFamilyPlanarScene(rng, &sc);
    for (int j = 0; j < 4; ++j) {
      const Eigen::Vector2d m = sc.cam.PixelToNormalised(sc.s_cur.segment<2>(2 * j));
      worst_depth = std::max(worst_depth, CheiralityDepthError(sc, Vec3(m.x(), m.y(), 1.0), sc.Z_cur(j)));
    }
    HomographyEstimate h;
    ASSERT_TRUE(EstimateHomography(sc.cam, sc.s_cur, sc.s_des, HomographyOptions{}, &h)) << c << ": " << h.message;
    HomographyDecomposition dec;
    ASSERT_TRUE(DecomposeHomography(sc.cam, h.G, sc.s_cur, sc.s_des, &dec)) << c << ": " << dec.message;
    int truth = -1;
    for (int k = 0; k < dec.num_candidates; ++k) {
      const HomographyCandidate& cd = dec.candidates[k];
      if (RotationErrorRad(cd.R, sc.kInD.R) < 1e-6 && (cd.n - sc.n).norm() < 1e-6 && (cd.t_d - sc.t_d()).norm() < 1e-6)
        truth = k;
    }
    ASSERT_GE(truth, 0) << "case " << c;
    EXPECT_TRUE(dec.candidates[truth].in_front && dec.candidates[truth].n.z() > 0.0) << "case " << c;
    int valid = 0;
    for (int k = 0; k < dec.num_candidates; ++k) valid += PhysicallyValid(sc, dec.candidates[k]) ? 1 : 0;
    EXPECT_EQ(dec.ambiguous, valid == 2) << "case " << c << ": " << valid << " valid candidates";
    EXPECT_TRUE(PhysicallyValid(sc, dec.candidates[dec.selected])) << "case " << c;
    ambiguous += dec.ambiguous ? 1 : 0;
    const double err_deg = RotationErrorRad(dec.R, sc.kInD.R) / kDeg;
    if (!(err_deg > 1.0)) {
      worst_right_deg = std::max(worst_right_deg, err_deg);
      continue;
    }
    ++wrong;
    worst_wrong_deg = std::max(worst_wrong_deg, err_deg);
    wrong_unambiguous += dec.ambiguous ? 0 : 1;
    double rms = 0.0, mx = 0.0;
    ASSERT_EQ(ScaledReprojectionErrorPx(sc.cam, dec.n, PointVec::Zero(4), dec.R, dec.t_d, sc.s_cur, sc.s_des, &rms, &mx),
              EstimateStatus::kOk);
    wrong_visible += mx < 1e-6 ? 0 : 1;  // a wrong branch the initial image could have excluded
    const Vec3 twin = TwinNormal(sc.t_d(), sc.n);  // +- (t_d - |t_d|^2 n* / 2) normalised
    EXPECT_LT(std::min((dec.n - twin).norm(), (dec.n + twin).norm()), 1e-6) << "case " << c;
  }
  EXPECT_LT(worst_depth, 1e-9);
  EXPECT_EQ(wrong_unambiguous, 0);
  EXPECT_EQ(wrong_visible, 0);
  EXPECT_LE(wrong, 84);  // the measured count of this seed: a worse tie-break shows here
  std::printf("  %d seeded planar cases (unknown_calibrated ranges, rotations 0-180 deg, translations 0.8 m): %d "
              "ambiguous (two candidates pass every physical test); wrong branch (> 1 deg) %d, all ambiguous and "
              "reproducing both images, up to %.1f deg; right ones within %.1e deg; cheirality depth error %.1e\n",
              kCases, ambiguous, wrong, worst_wrong_deg, worst_right_deg, worst_depth);
}

// Rule 3 with a third image (DecompositionOptions::consistent_with): the twofold ambiguity that two images
// cannot decide (above) is decided by a third image of the plane against the same desired image: the true normal
// is a candidate of both pairs, each twin depends on its pair's displacement. Over 1000 seeded planar cases of the
// same ranges, the third image half-way along the true displacement: every ambiguous case is decided by it and
// none takes the twin, where the prior alone takes it in some (so this could fail).
TEST(Homography, AThirdImageDecidesThePlanarBranch) {
  std::mt19937_64 rng(2603);
  const int kCases = 1000;
  int used = 0, ambiguous = 0, wrong_prior = 0, wrong_other = 0;
  for (int c = 0; c < kCases; ++c) {
    Scene sc;
    MakeFamilyPlanarScene(rng, &sc);
    const Pose mInD{ThetaUToRotation(0.5 * RotationToThetaU(sc.kInD.R)), 0.5 * sc.kInD.t};
    ImageVec s_mid;
    PointVec Z_mid;
    if (!ProjectPoints(sc.cam, mInD.Inverse() * sc.dTo, sc.X_o, &s_mid, &Z_mid, 0.05)) continue;
    ++used;
    HomographyEstimate h0, h1;
    ASSERT_TRUE(EstimateHomography(sc.cam, sc.s_cur, sc.s_des, HomographyOptions{}, &h0)) << c;
    ASSERT_TRUE(EstimateHomography(sc.cam, s_mid, sc.s_des, HomographyOptions{}, &h1)) << c;
    HomographyDecomposition d0, prior, other;
    ASSERT_TRUE(DecomposeHomography(sc.cam, h0.G, sc.s_cur, sc.s_des, &d0)) << c << ": " << d0.message;
    DecompositionOptions opt;
    for (int k = 0; k < d0.num_candidates; ++k) {
      if (d0.candidates[k].in_front && d0.candidates[k].n.z() > 0.0) opt.consistent_with.push_back(d0.candidates[k].n);
    }
    ASSERT_TRUE(DecomposeHomography(sc.cam, h1.G, s_mid, sc.s_des, &prior)) << c << ": " << prior.message;
    ASSERT_TRUE(DecomposeHomography(sc.cam, h1.G, s_mid, sc.s_des, opt, &other)) << c << ": " << other.message;
    EXPECT_EQ(other.ambiguous, prior.ambiguous) << "case " << c;
    EXPECT_EQ(other.decided_by_other_view, other.ambiguous) << "case " << c;
    EXPECT_FALSE(prior.decided_by_other_view);
    ambiguous += other.ambiguous ? 1 : 0;
    auto wrong = [&](const HomographyDecomposition& d) {
      return RotationErrorRad(d.R, mInD.R) > 1e-6 || (d.n - sc.n).norm() > 1e-6 || (d.t_d - mInD.t / sc.d).norm() > 1e-6;
    };
    wrong_prior += wrong(prior) ? 1 : 0;
    wrong_other += wrong(other) ? 1 : 0;
  }
  EXPECT_GT(used, 900);
  EXPECT_EQ(wrong_other, 0);
  EXPECT_GT(wrong_prior, 0);
  std::printf("  %d seeded planar cases with a third image half-way: %d ambiguous; wrong branch with the prior %d, "
              "with the third image %d\n", used, ambiguous, wrong_prior, wrong_other);
}

// Rule 4 (issue 26): with 10-50 % errors on the intrinsics A-hat^{-1} G A-hat is no Euclidean homography of the
// scene and every exact factorisation can put a point behind a camera; the decomposition then fits the scaled pose
// of smallest pixel error with every point in front instead of refusing. Over seeded planar cases of the family's
// ranges under such a camera: none refused, every fitted result has every point in front of both cameras (checked
// here from the images) with n*_z > 0 and reports its own RMS; some cases need the fit; with the true camera none.
TEST(Homography, ConstrainedFitWhenNoCandidateIsInFront) {
  std::mt19937_64 rng(2602);
  const int kCases = 400;
  int fitted = 0, fitted_exact = 0;
  double worst_rms = 0.0;
  for (int c = 0; c < kCases; ++c) {
    Scene sc;
    MakeFamilyPlanarScene(rng, &sc);
    Camera est = sc.cam;
    auto off = [&rng]() { return (U(rng, 0.0, 1.0) < 0.5 ? -1.0 : 1.0) * U(rng, 0.10, 0.50); };
    est.au *= 1.0 + off();
    est.av *= 1.0 + off();
    est.u0 *= 1.0 + off();
    est.v0 *= 1.0 + off();
    for (const Camera* cam : {&sc.cam, &est}) {
      HomographyEstimate h;
      ASSERT_TRUE(EstimateHomography(*cam, sc.s_cur, sc.s_des, HomographyOptions{}, &h)) << c << ": " << h.message;
      HomographyDecomposition dec;
      ASSERT_TRUE(DecomposeHomography(*cam, h.G, sc.s_cur, sc.s_des, &dec)) << "case " << c << ": " << dec.message;
      if (!dec.fitted) continue;
      (cam == &est ? fitted : fitted_exact) += 1;
      EXPECT_EQ(dec.selected, -1);
      EXPECT_GT(dec.n.z(), 0.0) << "case " << c;
      for (int j = 0; j < 4; ++j) {
        const Eigen::Vector2d md = cam->PixelToNormalised(sc.s_des.segment<2>(2 * j));
        const Vec3 X = Vec3(md.x(), md.y(), 1.0) / dec.n.dot(Vec3(md.x(), md.y(), 1.0));  // X* / d*
        EXPECT_GT(X.z(), 0.0) << "case " << c << " point " << j;
        EXPECT_GT((dec.R.transpose() * (X - dec.t_d)).z(), 0.0) << "case " << c << " point " << j;
      }
      double rms = 0.0, mx = 0.0;
      ASSERT_EQ(ScaledReprojectionErrorPx(*cam, dec.n, PointVec::Zero(4), dec.R, dec.t_d, sc.s_cur, sc.s_des, &rms, &mx),
                EstimateStatus::kOk);
      EXPECT_NEAR(rms, dec.fitted_rms_px, 1e-9) << "case " << c;
      worst_rms = std::max(worst_rms, rms);
    }
  }
  EXPECT_EQ(fitted_exact, 0);
  EXPECT_GT(fitted, 0);
  std::printf("  %d seeded planar cases under a camera 10-50 %% off: %d fitted (rule 4), their RMS up to %.1f px\n",
              kCases, fitted, worst_rms);
}

TEST(Homography, NoisyRefinementNeverWorseThanLinear) {
  std::mt19937_64 rng(204);
  std::vector<double> lin, ref;
  int improved = 0;
  const int kCases = 150;
  for (int c = 0; c < kCases; ++c) {
    Scene sc;
    sc.X_o = RandomPlanarPoints(rng, 8);
    MakeScene(rng, &sc, kFrontal);
    const ImageVec sk = AddNoise(rng, sc.s_cur, 0.5), sd = AddNoise(rng, sc.s_des, 0.5);
    HomographyEstimate h;
    ASSERT_TRUE(EstimateHomography(sc.cam, sk, sd, HomographyOptions{}, &h)) << h.message;
    ASSERT_LE(h.transfer_rms_px_refined, h.transfer_rms_px_linear * (1.0 + 1e-9)) << "case " << c;
    improved += h.transfer_rms_px_refined < h.transfer_rms_px_linear * (1.0 - 1e-6) ? 1 : 0;
    HomographyOptions lo;
    lo.refine = false;
    HomographyEstimate hl;
    ASSERT_TRUE(EstimateHomography(sc.cam, sk, sd, lo, &hl));
    HomographyDecomposition dl, dr;
    if (DecomposeHomography(sc.cam, hl.G, sk, sd, &dl) && DecomposeHomography(sc.cam, h.G, sk, sd, &dr)) {
      lin.push_back(RotationErrorRad(dl.R, sc.kInD.R) / kDeg);
      ref.push_back(RotationErrorRad(dr.R, sc.kInD.R) / kDeg);
    }
  }
  EXPECT_GT(improved, kCases / 2);
  EXPECT_GE(lin.size(), 100u);
  std::printf(
      "  homography 8 points, 0.5 px noise on both images, %d cases (%d improved): median R_k error from "
      "the decomposition: linear %.4f deg, refined %.4f deg (%zu decomposed)\n",
      kCases, improved, Median(lin), Median(ref), lin.size());
}

TEST(Homography, FourPointsInterpolateExactly) {
  // With 4 matches G has as many constraints as DOF: the transfer error is 0 even with noise. OpenCV's linear
  // step (eigenvectors of the normal equations, no polishing for n = 4) leaves ~1e-5 px; Ceres removes it.
  std::mt19937_64 rng(205);
  Scene sc;
  sc.X_o = RandomPlanarPoints(rng, 4);
  MakeScene(rng, &sc);
  HomographyEstimate h;
  ASSERT_TRUE(EstimateHomography(sc.cam, AddNoise(rng, sc.s_cur, 0.5), sc.s_des, HomographyOptions{}, &h));
  EXPECT_LT(h.transfer_rms_px_linear, 1e-3);
  EXPECT_LT(h.transfer_rms_px_refined, 1e-8);
}

void ExpectFinite(const HomographyEstimate& h) {
  EXPECT_TRUE(h.G.allFinite() && h.H.allFinite());
  EXPECT_TRUE(std::isfinite(h.transfer_rms_px_linear) && std::isfinite(h.transfer_rms_px_refined));
  EXPECT_FALSE(h.message.empty());
}

TEST(HomographyDegenerate, NamedStatuses) {
  std::mt19937_64 rng(206);
  Scene sc;
  sc.X_o = RandomPlanarPoints(rng, 5);
  MakeScene(rng, &sc);
  HomographyEstimate h;
  const HomographyOptions o;
  EXPECT_FALSE(EstimateHomography(sc.cam, sc.s_cur.head(6), sc.s_des.head(6), o, &h));
  EXPECT_EQ(h.status, EstimateStatus::kTooFewPoints);
  ExpectFinite(h);
  {  // collinear
    Points3 L(3, 5);
    for (int j = 0; j < 5; ++j) L.col(j) = Vec3(0.06 * j - 0.12, 0.03 * j - 0.06, 0.0);
    ImageVec sk, sd;
    ProjectPoints(sc.cam, sc.cTo(), L, &sk, nullptr);
    ProjectPoints(sc.cam, sc.dTo, L, &sd, nullptr);
    EXPECT_FALSE(EstimateHomography(sc.cam, sk, sd, o, &h));
    EXPECT_EQ(h.status, EstimateStatus::kCollinear);
    ExpectFinite(h);
  }
  {  // duplicated: 4 matches, 2 identical
    ImageVec sk = sc.s_cur.head(8), sd = sc.s_des.head(8);
    sk.segment<2>(6) = sk.segment<2>(2);
    sd.segment<2>(6) = sd.segment<2>(2);
    EXPECT_FALSE(EstimateHomography(sc.cam, sk, sd, o, &h));
    EXPECT_EQ(h.status, EstimateStatus::kRankDeficient);
    ExpectFinite(h);
  }
  {  // 3 collinear points out of 4
    Points3 P(3, 4);
    P << -0.1, 0.0, 0.1, 0.05, -0.1, 0.0, 0.1, 0.12, 0, 0, 0, 0;
    ImageVec sk, sd;
    ProjectPoints(sc.cam, sc.cTo(), P, &sk, nullptr);
    ProjectPoints(sc.cam, sc.dTo, P, &sd, nullptr);
    EXPECT_FALSE(EstimateHomography(sc.cam, sk, sd, o, &h));
    EXPECT_EQ(h.status, EstimateStatus::kRankDeficient);
    ExpectFinite(h);
  }
  {  // NaN
    ImageVec sk = sc.s_cur;
    sk(0) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(EstimateHomography(sc.cam, sk, sc.s_des, o, &h));
    EXPECT_EQ(h.status, EstimateStatus::kInvalidInput);
    ExpectFinite(h);
  }
  {  // a point of the plane behind the current camera (pinhole image through Z < 0)
    const Pose kInD{Mat3::Identity(), Vec3(0.0, 0.0, 0.0)};
    // Plane Z* = 1 in F*; current camera translated to Z = 1.05 and looking along +Z: the points with Z* < 1.05
    // are behind it. A tilted plane through both sides.
    Points3 X(3, 5);
    X << -0.2, 0.2, 0.2, -0.2, 0.05,  //
        -0.2, -0.2, 0.2, 0.2, 0.1,    //
        0.9, 0.9, 1.3, 1.3, 1.1;
    const Pose cInD{Mat3::Identity(), Vec3(0.0, 0.0, 1.0)};
    ImageVec sk(10), sd(10);
    for (int j = 0; j < 5; ++j) {
      sd.segment<2>(2 * j) = sc.cam.Project(X.col(j));
      sk.segment<2>(2 * j) = sc.cam.Project(cInD.Inverse().Apply(X.col(j)));
    }
    EXPECT_FALSE(EstimateHomography(sc.cam, sk, sd, o, &h));
    EXPECT_EQ(h.status, EstimateStatus::kBehindCamera) << ToString(h.status) << ": " << h.message;
    ExpectFinite(h);
    (void)kInD;
  }
  {  // decomposition of a singular / non-finite G
    HomographyDecomposition dec;
    Mat3 S = TrueG(sc);
    S.col(2) = S.col(0);
    EXPECT_FALSE(DecomposeHomography(sc.cam, S, sc.s_cur, sc.s_des, &dec));
    EXPECT_EQ(dec.status, EstimateStatus::kRankDeficient);
    S(0, 0) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(DecomposeHomography(sc.cam, S, sc.s_cur, sc.s_des, &dec));
    EXPECT_EQ(dec.status, EstimateStatus::kInvalidInput);
    EXPECT_TRUE(dec.R.allFinite() && dec.t_d.allFinite() && dec.n.allFinite());
  }
}

// ---------------------------------------------------------------------------------------------------------------
// Fundamental-matrix route (non-planar target)

TEST(FundamentalRoute, NoiselessRecoversThePlaneHomography) {
  std::mt19937_64 rng(301);
  const std::array<int, 3> plane = {0, 1, 2};  // plane A (z_o = 0) of ThreePlanesNinePoints
  double worst = 0.0, worst_R = 0.0;
  for (int c = 0; c < 100; ++c) {
    Scene sc;
    sc.X_o = ThreePlanesNinePoints(0.25);
    MakeScene(rng, &sc, kFrontal);
    FundamentalHomographyEstimate f;
    ASSERT_TRUE(EstimatePlaneHomographyFromFundamental(sc.cam, sc.s_cur, sc.s_des, plane, HomographyOptions{}, &f))
        << f.message;
    const Mat3 Gt = TrueG(sc);
    worst = std::max(worst, (UnitScale(f.G, Gt) - Gt / Gt.norm()).norm());
    EXPECT_LE(f.cost_refined, f.cost_linear * (1.0 + 1e-9) + 1e-18);
    // F = [e']x G is the true fundamental matrix: epipolar residuals of all points vanish.
    EXPECT_LT(f.epipolar_rms_px_refined, 1e-6);
    // And the decomposition of G with the 3 plane points gives the pose back.
    ImageVec pk(6), pd(6);
    for (int i = 0; i < 3; ++i) {
      pk.segment<2>(2 * i) = sc.s_cur.segment<2>(2 * plane[i]);
      pd.segment<2>(2 * i) = sc.s_des.segment<2>(2 * plane[i]);
    }
    HomographyDecomposition dec;
    ASSERT_TRUE(DecomposeHomography(sc.cam, f.G, pk, pd, &dec)) << dec.message;
    worst_R = std::max(worst_R, RotationErrorRad(dec.R, sc.kInD.R));
  }
  EXPECT_LT(worst, 1e-8);
  EXPECT_LT(worst_R, 1e-8);
  std::printf(
      "  fundamental route, 100 noiseless cases: worst |G - G_true| (unit scale) %.2e, R from the "
      "decomposition %.2e rad\n",
      worst, worst_R);
}

TEST(FundamentalRoute, NoisyRefinementNeverWorseThanLinear) {
  std::mt19937_64 rng(302);
  const std::array<int, 3> plane = {0, 1, 2};
  std::vector<double> lin, ref;
  for (int c = 0; c < 120; ++c) {
    Scene sc;
    sc.X_o = ThreePlanesNinePoints(0.25);
    MakeScene(rng, &sc, kFrontal);
    const ImageVec sk = AddNoise(rng, sc.s_cur, 0.5), sd = AddNoise(rng, sc.s_des, 0.5);
    FundamentalHomographyEstimate f;
    ASSERT_TRUE(EstimatePlaneHomographyFromFundamental(sc.cam, sk, sd, plane, HomographyOptions{}, &f)) << f.message;
    ASSERT_LE(f.cost_refined, f.cost_linear * (1.0 + 1e-9)) << "case " << c;
    ImageVec pk(6), pd(6);
    for (int i = 0; i < 3; ++i) {
      pk.segment<2>(2 * i) = sk.segment<2>(2 * plane[i]);
      pd.segment<2>(2 * i) = sd.segment<2>(2 * plane[i]);
    }
    HomographyOptions lo;
    lo.refine = false;
    FundamentalHomographyEstimate fl;
    ASSERT_TRUE(EstimatePlaneHomographyFromFundamental(sc.cam, sk, sd, plane, lo, &fl));
    HomographyDecomposition dl, dr;
    if (DecomposeHomography(sc.cam, fl.G, pk, pd, &dl) && DecomposeHomography(sc.cam, f.G, pk, pd, &dr)) {
      lin.push_back(RotationErrorRad(dl.R, sc.kInD.R) / kDeg);
      ref.push_back(RotationErrorRad(dr.R, sc.kInD.R) / kDeg);
    }
  }
  std::printf(
      "  fundamental route 9 points, 0.5 px noise, 120 cases: median R_k error from the decomposition: "
      "linear %.4f deg, refined %.4f deg (%zu decomposed)\n",
      Median(lin), Median(ref), lin.size());
}

TEST(FundamentalRoute, NamedStatuses) {
  std::mt19937_64 rng(303);
  Scene sc;
  sc.X_o = ThreePlanesNinePoints(0.25);
  MakeScene(rng, &sc);
  const HomographyOptions o;
  FundamentalHomographyEstimate f;
  EXPECT_FALSE(EstimatePlaneHomographyFromFundamental(sc.cam, sc.s_cur.head(14), sc.s_des.head(14), {0, 1, 2}, o, &f));
  EXPECT_EQ(f.status, EstimateStatus::kTooFewPoints);
  EXPECT_FALSE(EstimatePlaneHomographyFromFundamental(sc.cam, sc.s_cur, sc.s_des, {0, 1, 1}, o, &f));
  EXPECT_EQ(f.status, EstimateStatus::kInvalidInput);
  EXPECT_FALSE(EstimatePlaneHomographyFromFundamental(sc.cam, sc.s_cur, sc.s_des, {0, 1, 9}, o, &f));
  EXPECT_EQ(f.status, EstimateStatus::kInvalidInput);
  ImageVec bad = sc.s_cur;
  bad(5) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(EstimatePlaneHomographyFromFundamental(sc.cam, bad, sc.s_des, {0, 1, 2}, o, &f));
  EXPECT_EQ(f.status, EstimateStatus::kInvalidInput);
  {  // plane points collinear: a target whose points 0, 1, 2 are on a line
    Points3 X = sc.X_o;
    X.col(2) = 0.5 * (X.col(0) + X.col(1));
    Scene s2 = sc;
    s2.X_o = X;
    ProjectPoints(s2.cam, s2.dTo, X, &s2.s_des, nullptr);
    ProjectPoints(s2.cam, s2.cTo(), X, &s2.s_cur, nullptr);
    EXPECT_FALSE(EstimatePlaneHomographyFromFundamental(s2.cam, s2.s_cur, s2.s_des, {0, 1, 2}, o, &f));
    EXPECT_EQ(f.status, EstimateStatus::kCollinear);
  }
  {  // all points coplanar: F is not defined
    Scene s2 = sc;
    s2.X_o = RandomPlanarPoints(rng, 9);
    ProjectPoints(s2.cam, s2.dTo, s2.X_o, &s2.s_des, nullptr);
    ProjectPoints(s2.cam, s2.cTo(), s2.X_o, &s2.s_cur, nullptr);
    EXPECT_FALSE(EstimatePlaneHomographyFromFundamental(s2.cam, s2.s_cur, s2.s_des, {0, 1, 2}, o, &f));
    EXPECT_EQ(f.status, EstimateStatus::kRankDeficient);
  }
  EXPECT_TRUE(f.G.allFinite() && f.H.allFinite() && f.F.allFinite() && f.epipole_current.allFinite());
}

// ---------------------------------------------------------------------------------------------------------------
// Scaled reconstruction: ratios (25), depth ratios (19), prediction (22)-(24).

TEST(Reconstruction, RatiosDepthRatiosAndPredictionMatchGroundTruth) {
  std::mt19937_64 rng(401);
  double worst_ratio = 0.0, worst_ratio_est = 0.0, worst_rho_on = 0.0, worst_rho_off = 0.0, worst_eq24 = 0.0,
         worst_pred = 0.0, worst_pred_rho = 0.0;
  for (int c = 0; c < 200; ++c) {
    Scene sc;
    sc.X_o = MixedPoints(rng, 4, 5);
    MakeScene(rng, &sc, kFrontal);
    const int n = 9;
    const Mat3 R = sc.kInD.R;
    const Vec3 td = sc.t_d();
    // Truth: d(M_j, Pi) = n*^T X*_j - d*, ratio_j = d / Z*_j.
    PointVec truth(n);
    for (int j = 0; j < n; ++j) truth(j) = (sc.n.dot(sc.dTo.Apply(sc.X_o.col(j))) - sc.d) / sc.Z_des(j);
    PointVec ratios;
    ASSERT_EQ(PlaneDistanceRatios(sc.cam, R, td, sc.n, sc.s_cur, sc.s_des, &ratios), EstimateStatus::kOk);
    worst_ratio = std::max(worst_ratio, (ratios - truth).cwiseAbs().maxCoeff());

    // The same with (R_i, t_di, n*) estimated from the 4 plane points.
    HomographyEstimate h;
    ASSERT_TRUE(EstimateHomography(sc.cam, sc.s_cur.head(8), sc.s_des.head(8), HomographyOptions{}, &h));
    HomographyDecomposition dec;
    ASSERT_TRUE(DecomposeHomography(sc.cam, h.G, sc.s_cur.head(8), sc.s_des.head(8), &dec));
    PointVec ratios_est;
    ASSERT_EQ(PlaneDistanceRatios(sc.cam, dec.R, dec.t_d, dec.n, sc.s_cur, sc.s_des, &ratios_est), EstimateStatus::kOk);
    worst_ratio_est = std::max(worst_ratio_est, (ratios_est - truth).cwiseAbs().maxCoeff());

    // (24) literally: mu p_k = G_k p* + ratio A R_k^T t_dk.
    const Mat3 G = HomographyFromScaledPose(sc.cam, R, td, sc.n);
    for (int j = 0; j < n; ++j) {
      const Vec3 q = G * Vec3(sc.s_des(2 * j), sc.s_des(2 * j + 1), 1.0) + truth(j) * sc.cam.K() * R.transpose() * td;
      worst_eq24 = std::max(worst_eq24, (q.head<2>() / q.z() - sc.s_cur.segment<2>(2 * j)).norm());
    }

    // (19): rho = Z_k / d*, on Pi (first 4) by the first form, every point by the second.
    PointVec rho_on, rho_off;
    ASSERT_EQ(DepthRatiosOnPlane(sc.cam, R, td, sc.n, sc.s_cur.head(8), &rho_on), EstimateStatus::kOk);
    ASSERT_EQ(DepthRatiosOffPlane(sc.cam, R, td, sc.s_cur, sc.s_des, &rho_off), EstimateStatus::kOk);
    for (int j = 0; j < n; ++j) {
      if (j < 4) worst_rho_on = std::max(worst_rho_on, std::abs(rho_on(j) - sc.Z_cur(j) / sc.d));
      worst_rho_off = std::max(worst_rho_off, std::abs(rho_off(j) - sc.Z_cur(j) / sc.d));
    }

    // Prediction at other poses along a path: (22)-(24) equal the true projection.
    ScaledScene scene;
    ASSERT_EQ(MakeScaledScene(sc.cam, sc.n, sc.s_des, ratios, &scene), EstimateStatus::kOk);
    for (int k = 0; k < 5; ++k) {
      const double a = k / 4.0;
      const Pose P = YToPose(a * PoseToY(sc.kInD));  // straight line in Y from F* to F_k
      ImageVec s_pred, s_true;
      PointVec rho, Z;
      const EstimateStatus st = PredictImage(scene, P.R, P.t / sc.d, &s_pred, &rho);
      const bool front = ProjectPoints(sc.cam, P.Inverse() * sc.dTo, sc.X_o, &s_true, &Z);
      if (!front) continue;
      ASSERT_EQ(st, EstimateStatus::kOk);
      worst_pred = std::max(worst_pred, (s_pred - s_true).cwiseAbs().maxCoeff());
      worst_pred_rho = std::max(worst_pred_rho, (rho - Z / sc.d).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LT(worst_ratio, 1e-8);
  EXPECT_LT(worst_ratio_est, 1e-8);
  EXPECT_LT(worst_eq24, 1e-8);
  EXPECT_LT(worst_rho_on, 1e-8);
  EXPECT_LT(worst_rho_off, 1e-8);
  EXPECT_LT(worst_pred, 1e-8);
  EXPECT_LT(worst_pred_rho, 1e-8);
  std::printf(
      "  reconstruction, 200 cases: ratio %.1e (estimated pose %.1e), eq.24 %.1e px, rho on %.1e, off %.1e, "
      "prediction %.1e px, rho %.1e\n",
      worst_ratio, worst_ratio_est, worst_eq24, worst_rho_on, worst_rho_off, worst_pred, worst_pred_rho);
}

TEST(Reconstruction, MethodSheetVariantsAreWrong) {
  // method.md's rho on Pi, (1 - n*^T R_k^T t_dk) / (n*^T R_k m_k), and (25) without the transpose, A R_i t_di,
  // disagree with the ground truth in our convention (t_dk in F*).
  std::mt19937_64 rng(402);
  double best_rho = 1e300, best_ratio = 1e300;
  for (int c = 0; c < 50; ++c) {
    Scene sc;
    sc.X_o = MixedPoints(rng, 4, 3);
    MakeScene(rng, &sc);
    const Mat3 R = sc.kInD.R, A = sc.cam.K();
    const Vec3 td = sc.t_d();
    double e_rho = 0.0, e_ratio = 0.0;
    for (int j = 0; j < 4; ++j) {
      const Vec3 m = A.inverse() * Vec3(sc.s_cur(2 * j), sc.s_cur(2 * j + 1), 1.0);
      e_rho = std::max(e_rho, std::abs((1.0 - sc.n.dot(R.transpose() * td)) / sc.n.dot(R * m) - sc.Z_cur(j) / sc.d));
    }
    const Mat3 G = HomographyFromScaledPose(sc.cam, R, td, sc.n);
    for (int j = 4; j < 7; ++j) {
      const Vec3 p = Vec3(sc.s_cur(2 * j), sc.s_cur(2 * j + 1), 1.0);
      const Vec3 cc = (G * Vec3(sc.s_des(2 * j), sc.s_des(2 * j + 1), 1.0)).cross(p);
      const Vec3 d = (A * R * td).cross(p);
      const double truth = (sc.n.dot(sc.dTo.Apply(sc.X_o.col(j))) - sc.d) / sc.Z_des(j);
      e_ratio = std::max(e_ratio, std::abs(cc.norm() / d.norm() - std::abs(truth)));
    }
    best_rho = std::min(best_rho, e_rho);
    best_ratio = std::min(best_ratio, e_ratio);
  }
  EXPECT_GT(best_rho, 1e-4);
  EXPECT_GT(best_ratio, 1e-4);
}

TEST(Reconstruction, DegenerateStatusesNeverNaN) {
  std::mt19937_64 rng(403);
  Scene sc;
  sc.X_o = MixedPoints(rng, 4, 3);
  MakeScene(rng, &sc);
  PointVec r;
  EXPECT_EQ(PlaneDistanceRatios(sc.cam, sc.kInD.R, Vec3::Zero(), sc.n, sc.s_cur, sc.s_des, &r),
            EstimateStatus::kRankDeficient);
  EXPECT_TRUE(r.allFinite());
  EXPECT_EQ(DepthRatiosOffPlane(sc.cam, sc.kInD.R, Vec3::Zero(), sc.s_cur, sc.s_des, &r),
            EstimateStatus::kRankDeficient);
  EXPECT_TRUE(r.allFinite());
  ImageVec bad = sc.s_cur;
  bad(1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(PlaneDistanceRatios(sc.cam, sc.kInD.R, sc.t_d(), sc.n, bad, sc.s_des, &r), EstimateStatus::kInvalidInput);
  EXPECT_EQ(DepthRatiosOnPlane(sc.cam, sc.kInD.R, sc.t_d(), sc.n, bad, &r), EstimateStatus::kInvalidInput);

  // Prediction with the camera moved past the target: points behind, status says so, output finite.
  PointVec ratios;
  ASSERT_EQ(PlaneDistanceRatios(sc.cam, sc.kInD.R, sc.t_d(), sc.n, sc.s_cur, sc.s_des, &ratios), EstimateStatus::kOk);
  ScaledScene scene;
  ASSERT_EQ(MakeScaledScene(sc.cam, sc.n, sc.s_des, ratios, &scene), EstimateStatus::kOk);
  ImageVec s;
  PointVec rho;
  EXPECT_EQ(PredictImage(scene, Mat3::Identity(), Vec3(0, 0, 2.0), &s, &rho), EstimateStatus::kBehindCamera);
  EXPECT_TRUE(s.allFinite() && rho.allFinite());
  EXPECT_EQ(PredictImage(scene, Mat3::Identity(), Vec3(0, 0, std::numeric_limits<double>::quiet_NaN()), &s, &rho),
            EstimateStatus::kBehindCamera);
  EXPECT_TRUE(s.allFinite() && rho.allFinite());
}

TEST(Reconstruction, PredictImageDoesNotAllocate) {
  std::mt19937_64 rng(404);
  Scene sc;
  sc.X_o = MixedPoints(rng, 4, 5);
  MakeScene(rng, &sc);
  PointVec ratios;
  ASSERT_EQ(PlaneDistanceRatios(sc.cam, sc.kInD.R, sc.t_d(), sc.n, sc.s_cur, sc.s_des, &ratios), EstimateStatus::kOk);
  ScaledScene scene;
  ASSERT_EQ(MakeScaledScene(sc.cam, sc.n, sc.s_des, ratios, &scene), EstimateStatus::kOk);
  ImageVec s;
  PointVec rho;
  const Vector6d Y = PoseToY(sc.kInD);
  g_mallocs = 0;
  g_counting = true;
  double sum = 0.0;
  for (int k = 0; k <= 100; ++k) {
    const Pose P = YToPose((k / 100.0) * Y);
    PredictImage(scene, P.R, P.t / sc.d, &s, &rho);
    sum += s(0) + rho(0);
  }
  g_counting = false;
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_EQ(g_mallocs.load(), 0);
}

// ---------------------------------------------------------------------------------------------------------------
// Non-planar target, one consistent reconstruction (issue 16).

// Truth of a scene for the plane of points {0, 1, 2} (z_o = 0): ratios d(M_j, Pi) / Z*_j.
PointVec TrueRatios(const Scene& sc) {
  const int n = static_cast<int>(sc.X_o.cols());
  PointVec r(n);
  for (int j = 0; j < n; ++j) r(j) = (sc.n.dot(sc.dTo.Apply(sc.X_o.col(j))) - sc.d) / sc.Z_des(j);
  return r;
}

// |sin| of the angle between two homogeneous 3-vectors (0: the same point of the projective plane).
double ProjectiveSin(const Vec3& a, const Vec3& b) { return a.normalized().cross(b.normalized()).norm(); }

// ||sym(G^T F)|| / (||G|| ||F||): 0 iff G is a plane homography of F (G^T F antisymmetric, Hartley-Zisserman 13.3).
double SymmetricPart(const Mat3& G, const Mat3& F) {
  const Mat3 S = G.transpose() * F;
  return (0.5 * (S + S.transpose())).norm() / (G.norm() * F.norm());
}

TEST(NonPlanarReconstruction, NoiselessRecoversTheTruth) {
  std::mt19937_64 rng(501);
  const std::array<int, 3> plane = {0, 1, 2};
  double worst_R = 0.0, worst_t = 0.0, worst_n = 0.0, worst_ratio = 0.0, worst_px = 0.0, worst_lin_px = 0.0;
  for (int c = 0; c < 100; ++c) {
    Scene sc;
    sc.X_o = c % 2 == 0 ? ThreePlanesNinePoints(0.25) : MixedPoints(rng, 3, 5 + c % 5);
    MakeScene(rng, &sc);  // any plane orientation: the epipole leaves no twofold ambiguity
    NonPlanarReconstruction r;
    ASSERT_TRUE(ReconstructNonPlanar(sc.cam, sc.s_cur, sc.s_des, plane, NonPlanarOptions{}, &r))
        << "case " << c << ": " << r.message;
    worst_R = std::max(worst_R, RotationErrorRad(r.R, sc.kInD.R));
    worst_t = std::max(worst_t, (r.t_d - sc.t_d()).norm());
    worst_n = std::max(worst_n, (r.n - sc.n).norm());
    worst_ratio = std::max(worst_ratio, (r.ratios - TrueRatios(sc)).cwiseAbs().maxCoeff());
    worst_px = std::max(worst_px, r.reprojection_max_px_refined);
    worst_lin_px = std::max(worst_lin_px, r.reprojection_max_px_linear);
  }
  EXPECT_LT(worst_R, 1e-9);
  EXPECT_LT(worst_t, 1e-9);
  EXPECT_LT(worst_n, 1e-9);
  EXPECT_LT(worst_ratio, 1e-9);
  EXPECT_LT(worst_px, 1e-9);
  EXPECT_LT(worst_lin_px, 1e-6);
  std::printf("  non-planar reconstruction, 100 noiseless cases: R %.1e rad, t_d %.1e, n* %.1e, ratios %.1e, "
              "reprojection %.1e px (linear step %.1e px)\n",
              worst_R, worst_t, worst_n, worst_ratio, worst_px, worst_lin_px);
}

// The reconstruction's epipole A-hat R^T t_d is the epipole e' of the measured F for any calibration error
// (the linear step takes it from there), where the old route (DecomposeHomography of the plane homography of F
// alone) gives another point; and with the true intrinsics its homography G = A (R^T - R^T t_d n*^T) A^{-1} is a
// plane homography of that same F: G^T F antisymmetric.
TEST(NonPlanarReconstruction, EpipoleAndHomographyComeFromTheMeasuredF) {
  std::mt19937_64 rng(502);
  const std::array<int, 3> plane = {0, 1, 2};
  NonPlanarOptions lin;
  lin.refine = false;
  double worst_e = 0.0, best_old_e = 1e300, worst_sym = 0.0, worst_sym_ref = 0.0, worst_e_ref = 0.0;
  for (int c = 0; c < 100; ++c) {
    Scene sc;
    sc.X_o = ThreePlanesNinePoints(0.25);
    MakeScene(rng, &sc, kFrontal);
    const double err = c % 2 == 0 ? 20.0 : -30.0;
    const Camera cam_hat = sc.cam.WithError(err);
    NonPlanarReconstruction r;
    ASSERT_TRUE(ReconstructNonPlanar(cam_hat, sc.s_cur, sc.s_des, plane, lin, &r)) << r.message;
    worst_e = std::max(worst_e, ProjectiveSin(EpipoleFromScaledPose(cam_hat, r.R, r.t_d), r.epipole_measured));
    EXPECT_LT((r.F.transpose() * r.epipole_measured).norm(), 1e-9);  // e' is the epipole of F
    // The old route: the homography of F decomposed on its own.
    FundamentalHomographyEstimate f;
    ASSERT_TRUE(EstimatePlaneHomographyFromFundamental(cam_hat, sc.s_cur, sc.s_des, plane, HomographyOptions{}, &f));
    ImageVec pk(6), pd(6);
    for (int i = 0; i < 3; ++i) {
      pk.segment<2>(2 * i) = sc.s_cur.segment<2>(2 * plane[i]);
      pd.segment<2>(2 * i) = sc.s_des.segment<2>(2 * plane[i]);
    }
    HomographyDecomposition dec;
    if (DecomposeHomography(cam_hat, f.G, pk, pd, &dec)) {
      best_old_e =
          std::min(best_old_e, ProjectiveSin(EpipoleFromScaledPose(cam_hat, dec.R, dec.t_d), f.epipole_current));
    }
    // True intrinsics: G of the reconstruction is a plane homography of the measured F, linear and refined.
    NonPlanarReconstruction rt, rr;
    ASSERT_TRUE(ReconstructNonPlanar(sc.cam, sc.s_cur, sc.s_des, plane, lin, &rt)) << rt.message;
    ASSERT_TRUE(ReconstructNonPlanar(sc.cam, sc.s_cur, sc.s_des, plane, NonPlanarOptions{}, &rr)) << rr.message;
    worst_sym = std::max(worst_sym, SymmetricPart(HomographyFromScaledPose(sc.cam, rt.R, rt.t_d, rt.n), rt.F));
    worst_sym_ref = std::max(worst_sym_ref, SymmetricPart(HomographyFromScaledPose(sc.cam, rr.R, rr.t_d, rr.n), rr.F));
    worst_e_ref =
        std::max(worst_e_ref, ProjectiveSin(EpipoleFromScaledPose(sc.cam, rr.R, rr.t_d), rr.epipole_measured));
  }
  EXPECT_LT(worst_e, 1e-9);
  EXPECT_GT(best_old_e, 1e-4);  // the defect this guards against
  EXPECT_LT(worst_sym, 1e-9);
  EXPECT_LT(worst_sym_ref, 1e-9);
  EXPECT_LT(worst_e_ref, 1e-9);
  std::printf("  epipole of the reconstruction vs e' of F, 100 cases at 20 / -30 %% intrinsic error: |sin| <= %.1e "
              "(old route: >= %.1e); true intrinsics: |sym(G^T F)| <= %.1e (refined %.1e)\n",
              worst_e, best_old_e, worst_sym, worst_sym_ref);
}

// The bundle adjustment never ends worse than the linear step, on 100 seeded noisy cases with and without
// calibration error; it does better in the median. With the true intrinsics the residual is the noise's; with
// wrong ones a model residual remains (no Euclidean structure seen by A-hat fits both images: A-hat^T F A-hat is
// not essential), printed, not bounded: it reaches several px on some of these wide random views at 50 %.
TEST(NonPlanarReconstruction, RefinementNeverWorseThanLinear) {
  std::mt19937_64 rng(503);
  const std::array<int, 3> plane = {0, 1, 2};
  std::vector<double> lin, ref;
  double worst_true_cam = 0.0, worst_wrong_cam = 0.0;
  for (int c = 0; c < 100; ++c) {
    Scene sc;
    sc.X_o = c % 2 == 0 ? ThreePlanesNinePoints(0.25) : MixedPoints(rng, 3, 7);
    MakeScene(rng, &sc, kFrontal);
    const ImageVec sk = AddNoise(rng, sc.s_cur, 0.5), sd = AddNoise(rng, sc.s_des, 0.5);
    const Camera cam_hat = sc.cam.WithError(U(rng, -50.0, 50.0) * (c % 3 == 0 ? 0.0 : 1.0));
    NonPlanarReconstruction r;
    const bool ok = ReconstructNonPlanar(cam_hat, sk, sd, plane, NonPlanarOptions{}, &r);
    ASSERT_TRUE(ok || r.status == EstimateStatus::kNotConverged) << "case " << c << ": " << r.message;
    ASSERT_LE(r.reprojection_rms_px_refined, r.reprojection_rms_px_linear * (1.0 + 1e-12)) << "case " << c;
    // What is reported is what PredictImage gives at (R, t_d).
    double rms = 0.0, mx = 0.0;
    ASSERT_EQ(ScaledReprojectionErrorPx(cam_hat, r.n, r.ratios, r.R, r.t_d, sk, sd, &rms, &mx), EstimateStatus::kOk);
    EXPECT_NEAR(rms, r.reprojection_rms_px_refined, 1e-12);
    lin.push_back(r.reprojection_rms_px_linear);
    ref.push_back(r.reprojection_rms_px_refined);
    // With the true intrinsics the residual is the noise's: 0.5 px in each image, below 5 sigma sqrt(2).
    if (c % 3 == 0) worst_true_cam = std::max(worst_true_cam, r.reprojection_max_px_refined);
    else worst_wrong_cam = std::max(worst_wrong_cam, r.reprojection_max_px_refined);
  }
  EXPECT_LT(worst_true_cam, 5.0 * 0.5 * std::sqrt(2.0));
  EXPECT_LT(Median(ref), Median(lin));
  std::printf("  non-planar reconstruction, 100 cases, 0.5 px noise, 0-50 %% intrinsic error: median initial-image "
              "RMS linear %.3f px, refined %.3f px; worst refined max %.3f px (true intrinsics), %.3f px (wrong)\n",
              Median(lin), Median(ref), worst_true_cam, worst_wrong_cam);
}

// The residual left under calibration error is the model's, not a local minimum of the bundle adjustment:
// started from the true structure (which A-hat does not fit), it ends no lower than ReconstructNonPlanar. (From
// the constrained linear step alone it did, by up to 1.6 px: hence the several starts of step 2; a start other
// than the constrained ones is taken only when it gains more than other_start_gain_px.)
TEST(NonPlanarReconstruction, ResidualUnderCalibrationErrorIsTheModels) {
  std::mt19937_64 rng(505);
  const std::array<int, 3> plane = {0, 1, 2};
  double worst_gap = 0.0, worst_rms = 0.0;
  int compared = 0;
  for (int c = 0; c < 30; ++c) {
    Scene sc;
    sc.X_o = ThreePlanesNinePoints(0.25);
    MakeScene(rng, &sc, kFrontal);
    const Camera cam_hat = sc.cam.WithError(c % 2 == 0 ? 50.0 : -30.0);
    NonPlanarReconstruction r, from_truth;
    ASSERT_TRUE(ReconstructNonPlanar(cam_hat, sc.s_cur, sc.s_des, plane, NonPlanarOptions{}, &r)) << r.message;
    const bool ok = RefineNonPlanar(cam_hat, sc.s_cur, sc.s_des, plane, NonPlanarOptions{}, sc.kInD.R, sc.t_d(), sc.n,
                                    TrueRatios(sc), &from_truth);
    if (!ok && from_truth.status == EstimateStatus::kBehindCamera) continue;  // the truth seen by A-hat: a point behind
    ASSERT_TRUE(ok) << from_truth.message;
    ++compared;
    EXPECT_LE(from_truth.reprojection_rms_px_refined, from_truth.reprojection_rms_px_linear * (1.0 + 1e-12));
    worst_gap = std::max(worst_gap, r.reprojection_rms_px_refined - from_truth.reprojection_rms_px_refined);
    worst_rms = std::max(worst_rms, r.reprojection_rms_px_refined);
  }
  // Within the margin by which a start other than the constrained ones must do better to be taken.
  EXPECT_LT(worst_gap, NonPlanarOptions{}.other_start_gain_px + 1e-9);
  EXPECT_GE(compared, 20);
  std::printf("  non-planar bundle adjustment at 50 / -30 %% error, %d of 30 cases: RMS from the linear step minus "
              "from the truth <= %.1e px, largest residual %.3f px\n",
              compared, worst_gap, worst_rms);
}

TEST(NonPlanarReconstruction, RefineNonPlanarChecksItsStart) {
  std::mt19937_64 rng(506);
  Scene sc;
  sc.X_o = ThreePlanesNinePoints(0.25);
  MakeScene(rng, &sc);
  NonPlanarReconstruction r;
  const NonPlanarOptions o;
  EXPECT_TRUE(RefineNonPlanar(sc.cam, sc.s_cur, sc.s_des, {0, 1, 2}, o, sc.kInD.R, sc.t_d(), sc.n, TrueRatios(sc), &r))
      << r.message;
  EXPECT_LT(r.reprojection_max_px_refined, 1e-9);
  EXPECT_FALSE(
      RefineNonPlanar(sc.cam, sc.s_cur, sc.s_des, {0, 1, 1}, o, sc.kInD.R, sc.t_d(), sc.n, TrueRatios(sc), &r));
  EXPECT_EQ(r.status, EstimateStatus::kInvalidInput);
  EXPECT_FALSE(RefineNonPlanar(sc.cam, sc.s_cur, sc.s_des, {0, 1, 2}, o, 2.0 * sc.kInD.R, sc.t_d(), sc.n,
                               TrueRatios(sc), &r));
  EXPECT_EQ(r.status, EstimateStatus::kInvalidInput);
  EXPECT_FALSE(RefineNonPlanar(sc.cam, sc.s_cur, sc.s_des, {0, 1, 2}, o, sc.kInD.R, sc.t_d(), sc.n,
                               TrueRatios(sc).head(5), &r));
  EXPECT_EQ(r.status, EstimateStatus::kInvalidInput);
  // A structure with a point behind the desired camera (d*/Z* <= 0).
  PointVec far = TrueRatios(sc);
  far(5) = 10.0;
  EXPECT_FALSE(RefineNonPlanar(sc.cam, sc.s_cur, sc.s_des, {0, 1, 2}, o, sc.kInD.R, sc.t_d(), sc.n, far, &r));
  EXPECT_EQ(r.status, EstimateStatus::kBehindCamera);
}

TEST(NonPlanarReconstruction, NamedStatusesAndOptions) {
  std::mt19937_64 rng(504);
  Scene sc;
  sc.X_o = ThreePlanesNinePoints(0.25);
  MakeScene(rng, &sc);
  EXPECT_TRUE(NonPlanarOptions{}.IsValid(nullptr));
  NonPlanarOptions bad;
  bad.max_iterations = 0;
  std::string err;
  EXPECT_FALSE(bad.IsValid(&err));
  EXPECT_NE(err.find("max_iterations"), std::string::npos) << err;
  NonPlanarOptions bad_gain;
  bad_gain.other_start_gain_px = -1.0;
  EXPECT_FALSE(bad_gain.IsValid(&err));
  EXPECT_NE(err.find("other_start_gain_px"), std::string::npos) << err;
  NonPlanarReconstruction r;
  EXPECT_FALSE(ReconstructNonPlanar(sc.cam, sc.s_cur, sc.s_des, {0, 1, 2}, bad, &r));
  EXPECT_EQ(r.status, EstimateStatus::kInvalidInput);
  EXPECT_FALSE(ReconstructNonPlanar(sc.cam, sc.s_cur.head(14), sc.s_des.head(14), {0, 1, 2}, NonPlanarOptions{}, &r));
  EXPECT_EQ(r.status, EstimateStatus::kTooFewPoints);
  ImageVec nan = sc.s_cur;
  nan(3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(ReconstructNonPlanar(sc.cam, nan, sc.s_des, {0, 1, 2}, NonPlanarOptions{}, &r));
  EXPECT_EQ(r.status, EstimateStatus::kInvalidInput);
  EXPECT_TRUE(r.R.allFinite() && r.t_d.allFinite() && r.n.allFinite());
}

}  // namespace
}  // namespace vsplan
