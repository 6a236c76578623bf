#include "estimators/pose.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <exception>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <sstream>
#include <vector>

#include "estimators/ceres_util.h"

namespace vsplan {
namespace {

// Singular values (decreasing) of the centred columns of P (D x n).
template <int D>
Eigen::Matrix<double, D, 1> CentredSingularValues(const Eigen::Matrix<double, D, Eigen::Dynamic>& P) {
  const Eigen::Matrix<double, D, 1> c = P.rowwise().mean();
  const Eigen::Matrix<double, D, Eigen::Dynamic> Q = P.colwise() - c;
  Eigen::JacobiSVD<Eigen::Matrix<double, D, Eigen::Dynamic>> svd(Q);
  return svd.singularValues();
}

// Number of distinct columns (distance > tol).
int DistinctColumns(const Points3& X, double tol) {
  int distinct = 0;
  for (int j = 0; j < X.cols(); ++j) {
    bool dup = false;
    for (int i = 0; i < j && !dup; ++i) dup = (X.col(i) - X.col(j)).norm() <= tol;
    if (!dup) ++distinct;
  }
  return distinct;
}

// Reprojection residual of the pinhole model (9) with the full intrinsics, px: 2 residuals, pose
// parameters angle-axis (3) and translation (3), X_c = R X_o + t.
struct ReprojectionResidual {
  ReprojectionResidual(const Camera& cam, const Eigen::Vector3d& X, const Eigen::Vector2d& p)
      : cam_(cam), X_(X), p_(p) {}
  template <typename T>
  bool operator()(const T* const aa, const T* const t, T* r) const {
    const T X[3] = {T(X_.x()), T(X_.y()), T(X_.z())};
    T Xc[3];
    ceres::AngleAxisRotatePoint(aa, X, Xc);
    Xc[0] += t[0];
    Xc[1] += t[1];
    Xc[2] += t[2];
    if (!(ceres::abs(Xc[2]) > T(1e-12))) return false;  // on the focal plane: undefined
    const T x = Xc[0] / Xc[2], y = Xc[1] / Xc[2];
    r[0] = T(cam_.au) * x + T(cam_.auv) * y + T(cam_.u0) - T(p_.x());
    r[1] = T(cam_.av) * y + T(cam_.v0) - T(p_.y());
    return true;
  }
  Camera cam_;
  Eigen::Vector3d X_;
  Eigen::Vector2d p_;
};

void Fail(PoseEstimate* out, EstimateStatus s, const std::string& msg) {
  out->status = s;
  out->message = msg;
  out->cTo = Pose{};
}

// Input checks shared by EstimatePose and RefinePose; sets out->planar.
bool CheckInput(const Camera& cam, const Points3& X_o, const ImageVec& s_px, const PoseOptions& opt,
                PoseEstimate* out) {
  std::string err;
  const int n = static_cast<int>(X_o.cols());
  if (!cam.IsValid(&err)) {
    Fail(out, EstimateStatus::kInvalidInput, "camera: " + err);
    return false;
  }
  if (s_px.size() != 2 * n) {
    std::ostringstream os;
    os << "image has " << s_px.size() << " values for " << n << " points (expected " << 2 * n << ")";
    Fail(out, EstimateStatus::kInvalidInput, os.str());
    return false;
  }
  if (n < 4) {
    Fail(out, EstimateStatus::kTooFewPoints, "pose needs >= 4 points, got " + std::to_string(n));
    return false;
  }
  if (!X_o.allFinite() || !s_px.allFinite()) {
    Fail(out, EstimateStatus::kInvalidInput, "model points and image must be finite");
    return false;
  }
  const Eigen::Matrix<double, 3, Eigen::Dynamic> P = X_o;
  const Eigen::Vector3d sv = CentredSingularValues<3>(P);
  if (!(sv(0) > 0.0) || sv(1) <= opt.collinear_tol * sv(0)) {
    Fail(out, EstimateStatus::kCollinear, "model points are collinear");
    return false;
  }
  Eigen::Matrix<double, 2, Eigen::Dynamic> img(2, n);
  for (int j = 0; j < n; ++j) img.col(j) = s_px.segment<2>(2 * j);
  const Eigen::Vector2d svi = CentredSingularValues<2>(img);
  if (!(svi(0) > 0.0) || svi(1) <= opt.collinear_tol * svi(0)) {
    Fail(out, EstimateStatus::kCollinear, "image points are collinear");
    return false;
  }
  if (DistinctColumns(X_o, 1e-9 * sv(0)) < 4) {
    Fail(out, EstimateStatus::kRankDeficient, "fewer than 4 distinct model points (duplicated points)");
    return false;
  }
  out->planar = sv(2) <= opt.coplanar_tol * sv(0);
  return true;
}

bool CheckInFront(const Camera& cam, const Points3& X_o, PoseEstimate* out) {
  ImageVec s;
  PointVec Z;
  if (!ProjectPoints(cam, out->cTo, X_o, &s, &Z)) {
    int j = 0;
    while (j + 1 < Z.size() && Z(j) > 1e-6) ++j;
    std::ostringstream os;
    os << "point " << j << " is behind the camera in the estimate (Z = " << Z(j) << " m)";
    Fail(out, EstimateStatus::kBehindCamera, os.str());
    return false;
  }
  return true;
}

// Ceres refinement of out->cTo in place; fills rms_px_refined, iterations, status (kOk or kNotConverged).
bool Refine(const Camera& cam, const Points3& X_o, const ImageVec& s_px, const PoseOptions& opt, PoseEstimate* out) {
  const Eigen::Vector3d aa0 = RotationToThetaU(out->cTo.R);
  double aa[3] = {aa0.x(), aa0.y(), aa0.z()};
  double t[3] = {out->cTo.t.x(), out->cTo.t.y(), out->cTo.t.z()};
  auto build = [&](ceres::Problem* problem) {
    for (int j = 0; j < X_o.cols(); ++j) {
      auto* cost = new ceres::AutoDiffCostFunction<ReprojectionResidual, 2, 3, 3>(
          new ReprojectionResidual(cam, X_o.col(j), s_px.segment<2>(2 * j)));
      ceres::LossFunction* loss = opt.huber_px > 0.0 ? new ceres::HuberLoss(opt.huber_px) : nullptr;
      problem->AddResidualBlock(cost, loss, aa, t);
    }
  };
  auto accept = [&](bool improved) {
    if (improved) {
      out->cTo = Pose{ThetaUToRotation(Eigen::Vector3d(aa[0], aa[1], aa[2])), Eigen::Vector3d(t[0], t[1], t[2])};
    }
    out->rms_px_refined = ReprojectionRmsPx(cam, X_o, s_px, out->cTo);
  };
  return estimators_internal::SolveRefinement(opt.max_iterations, out, build, accept);
}

struct Candidate {
  Pose cTo;
  double rms = 0.0;
  bool front = false;
};

bool InFront(const Points3& X_o, const Pose& cTo) {
  for (int j = 0; j < X_o.cols(); ++j)
    if (!(cTo.Apply(X_o.col(j)).z() > 1e-6)) return false;
  return true;
}

bool SamePose(const Pose& a, const Pose& b) {
  return (a.R - b.R).norm() <= 1e-9 && (a.t - b.t).norm() <= 1e-9 * std::max(1.0, a.t.norm());
}

// Smallest reprojection error among the candidates in front of the camera (among all when none is).
int BestCandidate(const std::vector<Candidate>& c) {
  int best = -1;
  for (int pass = 0; pass < 2 && best < 0; ++pass) {
    for (int i = 0; i < static_cast<int>(c.size()); ++i) {
      if (pass == 0 && !c[i].front) continue;
      if (best < 0 || c[i].rms < c[best].rms) best = i;
    }
  }
  return best;
}

}  // namespace

double ReprojectionRmsPx(const Camera& cam, const Points3& X_o, const ImageVec& s_px, const Pose& cTo) {
  const int n = static_cast<int>(X_o.cols());
  if (n == 0) return 0.0;
  double sum = 0.0;
  for (int j = 0; j < n; ++j) sum += (cam.Project(cTo.Apply(X_o.col(j))) - s_px.segment<2>(2 * j)).squaredNorm();
  return std::sqrt(sum / n);
}

namespace {

bool EstimatePoseImpl(const Camera& cam, const Points3& X_o, const ImageVec& s_px, const PoseOptions& opt,
                      PoseEstimate* out) {
  *out = PoseEstimate{};
  if (!CheckInput(cam, X_o, s_px, opt, out)) return false;
  const int n = static_cast<int>(X_o.cols());

  // Linear / closed-form step (OpenCV): both IPPE solutions for a coplanar target (SQPnP when neither has every
  // point in front), SQPnP otherwise (and EPnP for n < 6 or when SQPnP's pose has a point behind). The linear
  // estimate is the candidate of smallest reprojection error among those with every point in front.
  std::vector<cv::Point3d> object(n);
  std::vector<cv::Point2d> image(n);
  for (int j = 0; j < n; ++j) {
    object[j] = cv::Point3d(X_o(0, j), X_o(1, j), X_o(2, j));
    image[j] = cv::Point2d(s_px(2 * j), s_px(2 * j + 1));
  }
  const Eigen::Matrix3d A = cam.K();
  const cv::Matx33d K(A(0, 0), A(0, 1), A(0, 2), A(1, 0), A(1, 1), A(1, 2), A(2, 0), A(2, 1), A(2, 2));
  const cv::Mat dist = cv::Mat::zeros(1, 5, CV_64F);
  std::vector<Candidate> cands;
  std::string cv_error;
  auto run = [&](int method) {
    try {
      std::vector<cv::Mat> rvecs, tvecs;
      const int k =
          cv::solvePnPGeneric(object, image, K, dist, rvecs, tvecs, false, static_cast<cv::SolvePnPMethod>(method));
      for (int i = 0; i < k && i < static_cast<int>(rvecs.size()) && i < static_cast<int>(tvecs.size()); ++i) {
        const Eigen::Vector3d r(rvecs[i].at<double>(0), rvecs[i].at<double>(1), rvecs[i].at<double>(2));
        const Eigen::Vector3d t(tvecs[i].at<double>(0), tvecs[i].at<double>(1), tvecs[i].at<double>(2));
        if (!r.allFinite() || !t.allFinite()) continue;
        Candidate c;
        c.cTo = Pose{ThetaUToRotation(r), t};
        c.rms = ReprojectionRmsPx(cam, X_o, s_px, c.cTo);
        c.front = InFront(X_o, c.cTo);
        if (std::isfinite(c.rms)) cands.push_back(c);
      }
    } catch (const std::exception& e) {  // cv::Exception derives from std::exception
      cv_error = e.what();
    } catch (...) {
      cv_error = "unknown exception";
    }
  };
  auto any_front = [&cands] {
    for (const Candidate& c : cands)
      if (c.front) return true;
    return false;
  };
  if (out->planar) {
    run(cv::SOLVEPNP_IPPE);
    if (!any_front()) run(cv::SOLVEPNP_SQPNP);
  } else {
    run(cv::SOLVEPNP_SQPNP);
    // SQPnP alone was seen to miss the pose of 4 non-coplanar points (3 of ~220 noiseless cases in
    // tests/estimators_test.cc); EPnP is cheap and covers the small-n cases.
    if (n < 6 || !any_front()) run(cv::SOLVEPNP_EPNP);
  }
  if (cands.empty()) {
    Fail(out, EstimateStatus::kRankDeficient,
         "OpenCV solvePnP found no pose" + (cv_error.empty() ? std::string() : ": " + cv_error));
    return false;
  }
  const int best = BestCandidate(cands);
  out->cTo = cands[best].cTo;
  out->rms_px_linear = out->rms_px_refined = cands[best].rms;
  out->status = EstimateStatus::kOk;
  if (!opt.refine) return CheckInFront(cam, X_o, out);

  // Refinement of the linear estimate and of the other candidates in front of the camera (the second IPPE
  // solution: the planar pose ambiguity); the smallest refined error wins, so it is <= the linear one.
  PoseEstimate best_ref;
  bool have = false, refined = false, best_front = false;
  int iterations = 0;
  for (int i = 0; i < static_cast<int>(cands.size()); ++i) {
    if (i != best && !cands[i].front) continue;
    bool duplicate = false;  // the same pose from two solvers: refine it once
    for (int k = 0; k < i && !duplicate; ++k) {
      duplicate = (k == best || cands[k].front) && SamePose(cands[k].cTo, cands[i].cTo);
    }
    if (duplicate) continue;
    PoseEstimate trial = *out;
    trial.cTo = cands[i].cTo;
    const bool ok = Refine(cam, X_o, s_px, opt, &trial);
    iterations += trial.iterations;
    const bool front = InFront(X_o, trial.cTo);  // in front first, then the smallest error
    if (!have || (front && !best_front) || (front == best_front && trial.rms_px_refined < best_ref.rms_px_refined)) {
      best_ref = trial;
      refined = ok;
      best_front = front;
      have = true;
    }
  }
  *out = best_ref;
  out->iterations = iterations;
  if (!CheckInFront(cam, X_o, out)) return false;
  return refined;
}

bool RefinePoseImpl(const Camera& cam, const Points3& X_o, const ImageVec& s_px, const PoseOptions& opt,
                    const Pose& cTo_init, PoseEstimate* out) {
  *out = PoseEstimate{};
  if (!CheckInput(cam, X_o, s_px, opt, out)) return false;
  if (!cTo_init.R.allFinite() || !cTo_init.t.allFinite()) {
    Fail(out, EstimateStatus::kInvalidInput, "initial pose must be finite");
    return false;
  }
  out->cTo = cTo_init;
  out->rms_px_linear = ReprojectionRmsPx(cam, X_o, s_px, out->cTo);
  out->rms_px_refined = out->rms_px_linear;
  out->status = EstimateStatus::kOk;
  const bool refined = Refine(cam, X_o, s_px, opt, out);
  if (!CheckInFront(cam, X_o, out)) return false;
  return refined;
}

}  // namespace

// Public entry points: no exception escapes (OpenCV and Ceres errors are also caught where they occur).
bool EstimatePose(const Camera& cam, const Points3& X_o, const ImageVec& s_px, const PoseOptions& opt,
                  PoseEstimate* out) {
  return CatchAll(out, Fail, [&] { return EstimatePoseImpl(cam, X_o, s_px, opt, out); });
}

bool RefinePose(const Camera& cam, const Points3& X_o, const ImageVec& s_px, const PoseOptions& opt,
                const Pose& cTo_init, PoseEstimate* out) {
  return CatchAll(out, Fail, [&] { return RefinePoseImpl(cam, X_o, s_px, opt, cTo_init, out); });
}

}  // namespace vsplan
