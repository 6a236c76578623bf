#include "estimators/reconstruction.h"

#include <Eigen/Dense>
#include <cmath>
#include <exception>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <sstream>
#include <vector>

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include "core/geometry.h"
#include "estimators/ceres_util.h"
#include "estimators/homography.h"

namespace vsplan {
namespace {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

Vec3 Hom(const ImageVec& s, int j) { return Vec3(s(2 * j), s(2 * j + 1), 1.0); }

// m = A^{-1} p for an upper-triangular A (skew kept), without forming the inverse.
Vec3 Normalised(const Camera& cam, double u, double v) {
  const Eigen::Vector2d m = cam.PixelToNormalised(Eigen::Vector2d(u, v));
  return Vec3(m.x(), m.y(), 1.0);
}

void SetMessage(std::string* message, const std::string& m) {
  if (message) *message = m;
}

bool CheckImages(const Camera& cam, const ImageVec& a, const ImageVec& b, EstimateStatus* st, std::string* message) {
  std::string err;
  if (!cam.IsValid(&err)) {
    *st = EstimateStatus::kInvalidInput;
    SetMessage(message, "camera: " + err);
    return false;
  }
  if (a.size() != b.size() || a.size() % 2 != 0) {
    *st = EstimateStatus::kInvalidInput;
    SetMessage(message, "the two images must have the same even size");
    return false;
  }
  if (!a.allFinite() || !b.allFinite()) {
    *st = EstimateStatus::kInvalidInput;
    SetMessage(message, "image points must be finite");
    return false;
  }
  return true;
}

bool FinitePose(const Mat3& R, const Vec3& t, EstimateStatus* st, std::string* message) {
  if (!R.allFinite() || !t.allFinite()) {
    *st = EstimateStatus::kInvalidInput;
    SetMessage(message, "rotation and translation must be finite");
    return false;
  }
  return true;
}

}  // namespace

namespace {
bool FitPlanarInFront(const Camera& cam, const ImageVec& s_cur, const ImageVec& s_des,
                      const std::vector<HomographyCandidate>& starts, HomographyCandidate* best);
}  // namespace

Mat3 HomographyFromScaledPose(const Camera& cam, const Mat3& R_k, const Vec3& t_dk, const Vec3& n_star) {
  const Mat3 A = cam.K();
  return A * (R_k.transpose() - R_k.transpose() * t_dk * n_star.transpose()) * A.inverse();  // eq. (22)
}

bool DecomposeHomography(const Camera& cam, const Mat3& G, const ImageVec& s_cur, const ImageVec& s_des,
                         HomographyDecomposition* out) {
  return DecomposeHomography(cam, G, s_cur, s_des, DecompositionOptions{}, out);
}

bool DecomposeHomography(const Camera& cam, const Mat3& G_any, const ImageVec& s_cur, const ImageVec& s_des,
                         const DecompositionOptions& opt, HomographyDecomposition* out) {
  *out = HomographyDecomposition{};
  auto fail = [out](EstimateStatus s, const std::string& m) {
    out->status = s;
    out->message = m;
    return false;
  };
  EstimateStatus st = EstimateStatus::kOk;
  if (!CheckImages(cam, s_cur, s_des, &st, &out->message)) return fail(st, out->message);
  const int n = static_cast<int>(s_cur.size() / 2);
  if (n < 3) return fail(EstimateStatus::kTooFewPoints, "decomposition needs >= 3 points of the plane");
  if (!G_any.allFinite()) return fail(EstimateStatus::kInvalidInput, "homography must be finite");
  if (!opt.normal_prior.allFinite()) return fail(EstimateStatus::kInvalidInput, "normal prior must be finite");
  Mat3 G, H;
  std::string msg;
  st = NormaliseHomography(cam, G_any, s_des, &G, &H, &msg);
  if (st != EstimateStatus::kOk) return fail(st, msg);

  std::vector<cv::Mat> Rs, ts, ns;
  int count = 0;
  try {
    // H is already A^{-1} G A at the Euclidean scale: decompose it with K = I. OpenCV's convention is
    // X_2 = R X_1 + t, plane n^T X_1 = d, H = R + t n^T / d; here camera 1 = F*, camera 2 = F_k.
    const cv::Matx33d Hc(H(0, 0), H(0, 1), H(0, 2), H(1, 0), H(1, 1), H(1, 2), H(2, 0), H(2, 1), H(2, 2));
    count = cv::decomposeHomographyMat(Hc, cv::Matx33d::eye(), Rs, ts, ns);
  } catch (const std::exception& e) {
    return fail(EstimateStatus::kRankDeficient, std::string("cv::decomposeHomographyMat threw: ") + e.what());
  }
  if (count <= 0 || count > 4 || static_cast<int>(Rs.size()) < count || static_cast<int>(ts.size()) < count ||
      static_cast<int>(ns.size()) < count) {
    return fail(EstimateStatus::kRankDeficient, "cv::decomposeHomographyMat returned no solution");
  }
  out->num_candidates = count;

  std::vector<Vec3> m_des(n), m_cur(n);
  for (int j = 0; j < n; ++j) {
    m_des[j] = Normalised(cam, s_des(2 * j), s_des(2 * j + 1));
    m_cur[j] = Normalised(cam, s_cur(2 * j), s_cur(2 * j + 1));
  }
  for (const Vec3& c : opt.consistent_with) {
    if (!c.allFinite()) return fail(EstimateStatus::kInvalidInput, "a normal of the other view must be finite");
  }
  int best = -1, best_other = -1, valid = 0;
  double best_score = -2.0, best_other_score = -2.0;
  for (int c = 0; c < count; ++c) {
    Mat3 Rcv;
    Vec3 tcv, ncv;
    for (int r = 0; r < 3; ++r) {
      for (int k = 0; k < 3; ++k) Rcv(r, k) = Rs[c].at<double>(r, k);
      tcv(r) = ts[c].at<double>(r, 0);
      ncv(r) = ns[c].at<double>(r, 0);
    }
    // Ours: H = R_k^T - R_k^T t_dk n*^T, so R_k = R_cv^T, t_dk = -R_cv^T t_cv, n* = n_cv.
    HomographyCandidate& cand = out->candidates[c];
    cand.R = Rcv.transpose();
    cand.t_d = -Rcv.transpose() * tcv;
    cand.n = ncv.normalized();
    if (!cand.R.allFinite() || !cand.t_d.allFinite() || !cand.n.allFinite()) continue;
    // Rule 1: every point in front of F* (n*^T m* > 0) and of F_k ((1 - n*^T t_dk) n*^T R_k m_k > 0, eq. 19).
    const double dk = 1.0 - cand.n.dot(cand.t_d);
    bool front = true;
    for (int j = 0; j < n && front; ++j) {
      front = cand.n.dot(m_des[j]) > 0.0 && dk * cand.n.dot(cand.R * m_cur[j]) > 0.0;
    }
    cand.in_front = front;
    cand.transfer_rms_px =
        SymmetricTransferRmsPx(HomographyFromScaledPose(cam, cand.R, cand.t_d, cand.n), s_cur, s_des);
    // Rule 2: the normal faces the desired camera (Pi seen from the front by F*).
    if (!front || !(cand.n.z() > 0.0)) continue;
    ++valid;
    // Rule 3: tie-break by the normal prior (default: the optical axis of F*).
    const double score = cand.n.dot(opt.normal_prior);
    if (score > best_score) {
      best_score = score;
      best = c;
    }
    for (const Vec3& other : opt.consistent_with) {
      const double agree = cand.n.dot(other.normalized());
      if (agree > best_other_score) {
        best_other_score = agree;
        best_other = c;
      }
    }
  }
  if (best < 0 && opt.fit_in_front) {
    // Rule 4: with wrong intrinsics A-hat^{-1} G A-hat is no Euclidean homography of the scene, and every exact
    // factorisation can put a point behind a camera. Then the scaled pose of smallest pixel error in the current
    // image with every point in front of both cameras (n*_z > 0), fitted from the candidates and from the
    // plane facing F* (FitPlanarInFront).
    std::vector<HomographyCandidate> starts;
    for (int c = 0; c < count; ++c) {
      for (int variant = 0; variant < 3; ++variant) {
        HomographyCandidate s = out->candidates[c];
        if (variant >= 1) s.n = Vec3::UnitZ();
        if (variant == 2) s.t_d.setZero();
        starts.push_back(s);
      }
    }
    starts.push_back(HomographyCandidate{});  // R = I, t_d = 0, n* = z
    HomographyCandidate fit;
    if (!FitPlanarInFront(cam, s_cur, s_des, starts, &fit)) {
      return fail(EstimateStatus::kBehindCamera,
                  "no decomposition candidate has every point in front of both cameras with n*_z > 0, and no "
                  "scaled pose fitted to the images has");
    }
    out->fitted = true;
    out->fitted_rms_px = fit.transfer_rms_px;
    out->R = fit.R;
    out->t_d = fit.t_d;
    out->n = fit.n;
    out->status = EstimateStatus::kOk;
    return true;
  }
  if (best < 0) {
    return fail(EstimateStatus::kBehindCamera,
                "no decomposition candidate has every point in front of both cameras with n*_z > 0");
  }
  out->ambiguous = valid > 1;
  if (out->ambiguous && best_other >= 0) {
    out->decided_by_other_view = true;
    best = best_other;
  }
  out->selected = best;
  out->R = out->candidates[best].R;
  out->t_d = out->candidates[best].t_d;
  out->n = out->candidates[best].n;
  out->status = EstimateStatus::kOk;
  return true;
}

EstimateStatus PlaneDistanceRatios(const Camera& cam, const Mat3& R_i, const Vec3& t_di, const Vec3& n_star,
                                   const ImageVec& s_ini, const ImageVec& s_des, PointVec* ratios,
                                   std::string* message) {
  EstimateStatus st = EstimateStatus::kOk;
  if (!CheckImages(cam, s_ini, s_des, &st, message) || !FinitePose(R_i, t_di, &st, message)) return st;
  if (!n_star.allFinite()) {
    SetMessage(message, "normal must be finite");
    return EstimateStatus::kInvalidInput;
  }
  const int n = static_cast<int>(s_ini.size() / 2);
  ratios->setZero(n);
  const Mat3 G = HomographyFromScaledPose(cam, R_i, t_di, n_star);  // eq. (22) at k = i
  const Vec3 b = cam.K() * (R_i.transpose() * t_di);                // A R_i^T t_di
  for (int j = 0; j < n; ++j) {
    const Vec3 p = Hom(s_ini, j);
    const Vec3 c = (G * Hom(s_des, j)).cross(p);  // G_i p* x p_i
    const Vec3 d = b.cross(p);                    // A R_i^T t_di x p_i
    if (!(d.norm() > 1e-12 * (b.norm() * p.norm()) && b.norm() > 0.0)) {
      std::ostringstream os;
      os << "point " << j << ": A R_i^T t_di x p_i = 0 (no translation, or the point is at the epipole)";
      SetMessage(message, os.str());
      ratios->setZero(n);
      return EstimateStatus::kRankDeficient;
    }
    // (24) x p_i: 0 = G_i p* x p_i + ratio (A R_i^T t_di x p_i), so ratio = -sign(c . d) ||c|| / ||d|| (eq. 25).
    (*ratios)(j) = (c.dot(d) > 0.0 ? -1.0 : 1.0) * c.norm() / d.norm();
  }
  return EstimateStatus::kOk;
}

EstimateStatus DepthRatiosOnPlane(const Camera& cam, const Mat3& R_k, const Vec3& t_dk, const Vec3& n_star,
                                  const ImageVec& s_k, PointVec* rho, std::string* message) {
  EstimateStatus st = EstimateStatus::kOk;
  if (!CheckImages(cam, s_k, s_k, &st, message) || !FinitePose(R_k, t_dk, &st, message)) return st;
  const int n = static_cast<int>(s_k.size() / 2);
  rho->setZero(n);
  const double num = 1.0 - n_star.dot(t_dk);  // d_k / d*: distance of F_k to Pi over d*
  st = EstimateStatus::kOk;
  for (int j = 0; j < n; ++j) {
    const double den = n_star.dot(R_k * Normalised(cam, s_k(2 * j), s_k(2 * j + 1)));
    if (!(std::abs(den) > 1e-12)) {
      SetMessage(message, "point " + std::to_string(j) + ": its ray is parallel to the plane");
      rho->setZero(n);
      return EstimateStatus::kRankDeficient;
    }
    (*rho)(j) = num / den;  // eq. (19), points of Pi
    if (!((*rho)(j) > 0.0) && st == EstimateStatus::kOk) {
      SetMessage(message, "point " + std::to_string(j) + " is behind the camera (rho <= 0)");
      st = EstimateStatus::kBehindCamera;
    }
  }
  return st;
}

EstimateStatus DepthRatiosOffPlane(const Camera& cam, const Mat3& R_k, const Vec3& t_dk, const ImageVec& s_k,
                                   const ImageVec& s_des, PointVec* rho, std::string* message) {
  EstimateStatus st = EstimateStatus::kOk;
  if (!CheckImages(cam, s_k, s_des, &st, message) || !FinitePose(R_k, t_dk, &st, message)) return st;
  const int n = static_cast<int>(s_k.size() / 2);
  rho->setZero(n);
  const Vec3 a = R_k.transpose() * t_dk;  // R_k^T t_dk: -(translation of F* seen in F_k) / d*
  if (!(a.norm() > 1e-12)) {
    SetMessage(message, "no translation: the depth of a point off the plane is not observable");
    return EstimateStatus::kRankDeficient;
  }
  for (int j = 0; j < n; ++j) {
    const Vec3 mk = Normalised(cam, s_k(2 * j), s_k(2 * j + 1));
    const Vec3 w = R_k.transpose() * Normalised(cam, s_des(2 * j), s_des(2 * j + 1));  // R_k^T m*
    const double den = a.cross(mk).norm();
    if (!(den > 1e-12 * a.norm() * mk.norm())) {
      SetMessage(message, "point " + std::to_string(j) + " is at the epipole");
      rho->setZero(n);
      return EstimateStatus::kRankDeficient;
    }
    const double sigma = a.cross(w).norm() / den;  // = Z_k / Z* (eq. 19)
    const double den2 = (sigma * mk - w).norm();
    if (!(den2 > 0.0)) {
      SetMessage(message, "point " + std::to_string(j) + ": degenerate depth");
      rho->setZero(n);
      return EstimateStatus::kRankDeficient;
    }
    (*rho)(j) = sigma * a.norm() / den2;  // eq. (19), any point
  }
  return EstimateStatus::kOk;
}

// ---- Non-planar target (issue 16) ----

bool NonPlanarOptions::IsValid(std::string* error) const {
  if (max_iterations < 1) {
    if (error) *error = "max_iterations must be >= 1, got " + std::to_string(max_iterations);
    return false;
  }
  if (!(other_start_gain_px >= 0.0) || !std::isfinite(other_start_gain_px)) {
    if (error) *error = "other_start_gain_px must be finite and >= 0, got " + std::to_string(other_start_gain_px);
    return false;
  }
  if (route.max_iterations < 1) {
    if (error) *error = "route.max_iterations must be >= 1, got " + std::to_string(route.max_iterations);
    return false;
  }
  return true;
}

Vec3 EpipoleFromScaledPose(const Camera& cam, const Mat3& R_k, const Vec3& t_dk) {
  return cam.K() * (R_k.transpose() * t_dk);  // the image of the centre of F* in F_k, up to scale (eq. 15)
}

EstimateStatus ScaledReprojectionErrorPx(const Camera& cam, const Vec3& n_star, const PointVec& ratios, const Mat3& R_k,
                                         const Vec3& t_dk, const ImageVec& s_k, const ImageVec& s_des, double* rms_px,
                                         double* max_px) {
  *rms_px = *max_px = std::numeric_limits<double>::infinity();
  if (s_k.size() != s_des.size()) return EstimateStatus::kInvalidInput;
  ScaledScene scene;
  EstimateStatus st = MakeScaledScene(cam, n_star, s_des, ratios, &scene);
  if (st != EstimateStatus::kOk) return st;
  ImageVec pred;
  st = PredictImage(scene, R_k, t_dk, &pred);
  if (st != EstimateStatus::kOk) return st;
  const int n = static_cast<int>(s_k.size() / 2);
  double sum = 0.0, worst = 0.0;
  for (int j = 0; j < n; ++j) {
    const double e = (pred.segment<2>(2 * j) - s_k.segment<2>(2 * j)).norm();
    sum += e * e;
    worst = std::max(worst, e);
  }
  *rms_px = n > 0 ? std::sqrt(sum / n) : 0.0;
  *max_px = worst;
  return std::isfinite(*rms_px) ? EstimateStatus::kOk : EstimateStatus::kInvalidInput;
}

namespace {

// Pixel residual (2) of one point in the initial image: q = R^T (m* - t_d w), w = d*/Z* (eq. 22-24 divided by A),
// with R^T = exp([delta]x) R0^T. Plane points: w = n^T m* (parameter n); others: w a parameter of its own.
struct InitialImageResidual {
  InitialImageResidual(const Camera& cam, const Mat3& R0t, const Vec3& m_des, const Eigen::Vector2d& p_ini)
      : au_(cam.au), auv_(cam.auv), u0_(cam.u0), av_(cam.av), v0_(cam.v0), R0t_(R0t), m_(m_des), p_(p_ini) {}
  template <typename T>
  bool Project(const T* delta, const T* td, const T& w, T* r) const {
    T x[3];
    for (int i = 0; i < 3; ++i) x[i] = T(m_(i)) - td[i] * w;
    T y[3];
    for (int i = 0; i < 3; ++i) y[i] = T(R0t_(i, 0)) * x[0] + T(R0t_(i, 1)) * x[1] + T(R0t_(i, 2)) * x[2];
    T q[3];
    ceres::AngleAxisRotatePoint(delta, y, q);
    if (!(q[2] > T(1e-12))) return false;  // behind the initial camera: reject the step
    const T xn = q[0] / q[2], yn = q[1] / q[2];
    r[0] = T(au_) * xn + T(auv_) * yn + T(u0_) - T(p_(0));
    r[1] = T(av_) * yn + T(v0_) - T(p_(1));
    return true;
  }
  double au_, auv_, u0_, av_, v0_;
  Mat3 R0t_;
  Vec3 m_;
  Eigen::Vector2d p_;
};

struct PlanePointResidual : InitialImageResidual {
  using InitialImageResidual::InitialImageResidual;
  template <typename T>
  bool operator()(const T* delta, const T* td, const T* n, T* r) const {
    const T w = n[0] * T(m_(0)) + n[1] * T(m_(1)) + n[2] * T(m_(2));
    if (!(w > T(0.0))) return false;
    return Project(delta, td, w, r);
  }
};

struct OffPlanePointResidual : InitialImageResidual {
  using InitialImageResidual::InitialImageResidual;
  template <typename T>
  bool operator()(const T* delta, const T* td, const T* w, T* r) const {
    if (!(w[0] > T(0.0))) return false;
    return Project(delta, td, w[0], r);
  }
};

struct Candidate {
  Mat3 R;
  Vec3 t_d, n;
  PointVec ratios;
  int clamped = 0;  // off-plane points whose linear depth was not in front of both cameras (started on Pi)
  double rms = std::numeric_limits<double>::infinity(), max = std::numeric_limits<double>::infinity();
  bool BetterThan(const Candidate& o) const { return clamped < o.clamped || (clamped == o.clamped && rms < o.rms); }
};

bool CompleteCandidate(const Camera& cam, const ImageVec& s_ini, const ImageVec& s_des, const std::array<int, 3>& idx,
                       Candidate* c);

// Step 1 for one sign of M = A^{-1} G A: R^T the rotation nearest M on the plane orthogonal to e-hat, then
// c n* = u from the plane points, then the ratios (25). False when a point is behind a camera.
bool ConstrainedDecomposition(const Camera& cam, const Mat3& M, const Vec3& e_hat, const ImageVec& s_ini,
                              const ImageVec& s_des, const std::array<int, 3>& idx, Candidate* c) {
  const Mat3 P = Mat3::Identity() - e_hat * e_hat.transpose();
  const Eigen::JacobiSVD<Mat3> svd(P * M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 D = Mat3::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() > 0.0 ? 1.0 : -1.0;
  const Mat3 Q = svd.matrixU() * D * svd.matrixV().transpose();  // R_i^T, maximises tr(Q^T P M)
  // Q m* - e-hat (u^T m*) ~ m_i at the plane points: u^T m* = (m_i x e) . (m_i x Q m*) / |m_i x e|^2.
  Mat3 A3;
  Vec3 b;
  for (int i = 0; i < 3; ++i) {
    const Vec3 md = Normalised(cam, s_des(2 * idx[i]), s_des(2 * idx[i] + 1));
    const Vec3 mi = Normalised(cam, s_ini(2 * idx[i]), s_ini(2 * idx[i] + 1));
    const Vec3 a = mi.cross(e_hat);
    if (!(a.norm() > 1e-12 * mi.norm())) return false;  // a plane point at the epipole
    A3.row(i) = md.transpose();
    b(i) = a.dot(mi.cross(Q * md)) / a.squaredNorm();
  }
  const Eigen::FullPivLU<Mat3> lu(A3);
  if (!lu.isInvertible()) return false;
  const Vec3 u = lu.solve(b);
  if (!(u.norm() > 0.0) || !u.allFinite()) return false;
  // c n* = u with n* unit and n*^T m* > 0 at the plane points (Pi in front of F*).
  const Vec3 md0 = Normalised(cam, s_des(2 * idx[0]), s_des(2 * idx[0] + 1));
  const double cc = (u.dot(md0) > 0.0 ? 1.0 : -1.0) * u.norm();
  c->n = u / cc;
  c->R = Q.transpose();
  c->t_d = c->R * (cc * e_hat);  // R^T t_d = c e-hat: A R^T t_d ~ e'
  return CompleteCandidate(cam, s_ini, s_des, idx, c);
}

// The depths of a candidate (R, t_d, n*): the ratios and the reprojection. False when a plane point is behind a
// camera or no depth puts an off-plane point in front of both.
bool CompleteCandidate(const Camera& cam, const ImageVec& s_ini, const ImageVec& s_des, const std::array<int, 3>& idx,
                       Candidate* c) {
  const Mat3 Q = c->R.transpose();
  // The ratios: w_j = d* / Z*_j from (24) crossed with m_i, in least squares (m_i x (a - w b) = 0 with
  // a = R^T m*, b = R^T t_d); a point whose w puts it behind a camera (with wrong intrinsics the linear
  // structure can be that far off) takes the w of smallest pixel error in front of both cameras on a log grid
  // and counts as clamped; the bundle adjustment moves it on.
  const int n = static_cast<int>(s_ini.size() / 2);
  const Vec3 bb = Q * c->t_d;
  c->ratios.setZero(n);
  c->clamped = 0;
  for (int j = 0; j < n; ++j) {
    const Vec3 md = Normalised(cam, s_des(2 * j), s_des(2 * j + 1));
    const Vec3 mi = Normalised(cam, s_ini(2 * j), s_ini(2 * j + 1));
    const double w_plane = c->n.dot(md);
    const bool plane_point = j == idx[0] || j == idx[1] || j == idx[2];
    if (plane_point) {
      if (!(w_plane > 0.0) || !((Q * (md - c->t_d * w_plane)).z() > 0.0)) return false;
      continue;
    }
    const Vec3 a = Q * md, mb = mi.cross(bb);
    const Eigen::Vector2d p = s_ini.segment<2>(2 * j);
    auto error_px = [&](double w) {  // pixel error of (24) at this w, infinite when behind a camera
      const Vec3 q = a - w * bb;
      if (!(w > 0.0) || !(q.z() > 1e-12)) return std::numeric_limits<double>::infinity();
      return (cam.NormalisedToPixel(Eigen::Vector2d(q.x() / q.z(), q.y() / q.z())) - p).norm();
    };
    double w = mb.squaredNorm() > 0.0 ? mi.cross(a).dot(mb) / mb.squaredNorm() : -1.0;
    if (!std::isfinite(error_px(w))) {
      // Behind a camera: the best w of a log grid around the plane's scale instead (a start for step 2).
      ++c->clamped;
      double best_e = std::numeric_limits<double>::infinity();
      const double scale = std::max(std::abs(w_plane), 1e-6);
      for (int g = -200; g <= 200; ++g) {
        const double wg = scale * std::pow(10.0, g / 50.0);
        const double e = error_px(wg);
        if (e < best_e) {
          best_e = e;
          w = wg;
        }
      }
      if (!std::isfinite(best_e)) return false;
    }
    c->ratios(j) = w_plane - w;
  }
  return ScaledReprojectionErrorPx(cam, c->n, c->ratios, c->R, c->t_d, s_ini, s_des, &c->rms, &c->max) ==
         EstimateStatus::kOk;
}

// Rule 4 of DecomposeHomography: every point on Pi (w = n*^T m*), the pixel error of (22)-(24) in the current
// image minimised over (R, t_d, n* unit) by Ceres from each start that has every point in front of both cameras
// (PlanePointResidual rejects a step that puts one behind); the result of smallest RMS that is still in front
// with n*_z > 0. False when no start is feasible or no result is. best->transfer_rms_px is the fit's RMS, px.
bool FitPlanarInFront(const Camera& cam, const ImageVec& s_cur, const ImageVec& s_des,
                      const std::vector<HomographyCandidate>& starts, HomographyCandidate* best) {
  const int n = static_cast<int>(s_cur.size() / 2);
  std::vector<Vec3> m_des(n), m_cur(n);
  for (int j = 0; j < n; ++j) {
    m_des[j] = Normalised(cam, s_des(2 * j), s_des(2 * j + 1));
    m_cur[j] = Normalised(cam, s_cur(2 * j), s_cur(2 * j + 1));
  }
  auto in_front = [&](const Mat3& R, const Vec3& t_d, const Vec3& nn) {
    if (!(nn.z() > 0.0) || !R.allFinite() || !t_d.allFinite()) return false;
    for (int j = 0; j < n; ++j) {
      const double w = nn.dot(m_des[j]);
      if (!(w > 0.0) || !((R.transpose() * (m_des[j] - t_d * w)).z() > 0.0)) return false;
    }
    return true;
  };
  PointVec zero = PointVec::Zero(n);
  double best_rms = std::numeric_limits<double>::infinity();
  for (const HomographyCandidate& s : starts) {
    if (!in_front(s.R, s.t_d, s.n)) continue;
    const Mat3 R0t = s.R.transpose();
    double delta[3] = {0.0, 0.0, 0.0};
    double td[3] = {s.t_d.x(), s.t_d.y(), s.t_d.z()};
    double nn[3] = {s.n.x(), s.n.y(), s.n.z()};
    try {
      ceres::Problem problem;
      for (int j = 0; j < n; ++j) {
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PlanePointResidual, 2, 3, 3, 3>(
                                     new PlanePointResidual(cam, R0t, m_des[j], s_cur.segment<2>(2 * j))),
                                 nullptr, delta, td, nn);
      }
      problem.SetManifold(nn, new ceres::SphereManifold<3>());
      ceres::Solver::Summary summary;
      ceres::Solve(estimators_internal::SolverOptions(100), &problem, &summary);
      if (!summary.IsSolutionUsable()) continue;
    } catch (...) {
      continue;
    }
    HomographyCandidate c;
    c.R = (ThetaUToRotation(Vec3(delta[0], delta[1], delta[2])) * R0t).transpose();
    c.t_d = Vec3(td[0], td[1], td[2]);
    c.n = Vec3(nn[0], nn[1], nn[2]).normalized();
    if (!in_front(c.R, c.t_d, c.n)) continue;
    double rms = 0.0, worst = 0.0;
    if (ScaledReprojectionErrorPx(cam, c.n, zero, c.R, c.t_d, s_cur, s_des, &rms, &worst) != EstimateStatus::kOk ||
        !(rms < best_rms)) {
      continue;
    }
    best_rms = rms;
    c.in_front = true;
    c.transfer_rms_px = rms;
    *best = c;
  }
  return std::isfinite(best_rms);
}

void FailNonPlanar(NonPlanarReconstruction* out, EstimateStatus s, const std::string& m) {
  out->status = s;
  out->message = m;
}

// Step 2: bundle adjustment of the scaled structure, A-hat fixed, from out->(R, t_d, n, ratios); replaces them
// only by a solution of no larger initial-image RMS.
bool BundleAdjustInPlace(const Camera& cam, const ImageVec& s_ini, const ImageVec& s_des,
                         const std::array<int, 3>& idx, const NonPlanarOptions& opt, NonPlanarReconstruction* out) {
  const int n = static_cast<int>(s_ini.size() / 2);
  const Mat3 R0t = out->R.transpose();
  double delta[3] = {0.0, 0.0, 0.0};
  double td[3] = {out->t_d.x(), out->t_d.y(), out->t_d.z()};
  double nn[3] = {out->n.x(), out->n.y(), out->n.z()};
  std::vector<bool> on_plane(n, false);
  for (int i = 0; i < 3; ++i) on_plane[idx[i]] = true;
  std::vector<double> w(n, 0.0);
  for (int j = 0; j < n; ++j) {
    w[j] = out->n.dot(Normalised(cam, s_des(2 * j), s_des(2 * j + 1))) - out->ratios(j);  // d*/Z*_j
  }
  auto build = [&](ceres::Problem* problem) {
    for (int j = 0; j < n; ++j) {
      const Vec3 md = Normalised(cam, s_des(2 * j), s_des(2 * j + 1));
      const Eigen::Vector2d pi = s_ini.segment<2>(2 * j);
      if (on_plane[j]) {
        problem->AddResidualBlock(new ceres::AutoDiffCostFunction<PlanePointResidual, 2, 3, 3, 3>(
                                      new PlanePointResidual(cam, R0t, md, pi)),
                                  nullptr, delta, td, nn);
      } else {
        problem->AddResidualBlock(new ceres::AutoDiffCostFunction<OffPlanePointResidual, 2, 3, 3, 1>(
                                      new OffPlanePointResidual(cam, R0t, md, pi)),
                                  nullptr, delta, td, &w[j]);
      }
    }
    problem->SetManifold(nn, new ceres::SphereManifold<3>());
  };
  auto accept = [&](bool improved) {
    if (!improved) return;
    Candidate c;
    Mat3 dR;
    const Vec3 dv(delta[0], delta[1], delta[2]);
    dR = ThetaUToRotation(dv);
    c.R = (dR * R0t).transpose();
    c.t_d = Vec3(td[0], td[1], td[2]);
    c.n = Vec3(nn[0], nn[1], nn[2]).normalized();
    c.ratios.resize(n);
    for (int j = 0; j < n; ++j) {
      c.ratios(j) = on_plane[j] ? 0.0 : c.n.dot(Normalised(cam, s_des(2 * j), s_des(2 * j + 1))) - w[j];
    }
    if (ScaledReprojectionErrorPx(cam, c.n, c.ratios, c.R, c.t_d, s_ini, s_des, &c.rms, &c.max) !=
            EstimateStatus::kOk ||
        !(c.rms <= out->reprojection_rms_px_refined)) {
      return;  // keep the linear step: the refinement is never worse
    }
    out->R = c.R;
    out->t_d = c.t_d;
    out->n = c.n;
    out->ratios = c.ratios;
    out->reprojection_rms_px_refined = c.rms;
    out->reprojection_max_px_refined = c.max;
  };
  return estimators_internal::SolveRefinement(opt.max_iterations, out, build, accept);
}

bool RefineNonPlanarImpl(const Camera& cam, const ImageVec& s_ini, const ImageVec& s_des,
                         const std::array<int, 3>& idx, const NonPlanarOptions& opt, const Mat3& R_init,
                         const Vec3& t_init, const Vec3& n_init, const PointVec& ratios_init,
                         NonPlanarReconstruction* out) {
  *out = NonPlanarReconstruction{};
  std::string err;
  EstimateStatus st = EstimateStatus::kOk;
  if (!opt.IsValid(&err)) {
    FailNonPlanar(out, EstimateStatus::kInvalidInput, "options: " + err);
    return false;
  }
  if (!CheckImages(cam, s_ini, s_des, &st, &err)) {
    FailNonPlanar(out, st, err);
    return false;
  }
  const int n = static_cast<int>(s_ini.size() / 2);
  if (n < 8) {
    FailNonPlanar(out, EstimateStatus::kTooFewPoints, "needs >= 8 points, got " + std::to_string(n));
    return false;
  }
  if (idx[0] < 0 || idx[1] < 0 || idx[2] < 0 || idx[0] >= n || idx[1] >= n || idx[2] >= n || idx[0] == idx[1] ||
      idx[1] == idx[2] || idx[0] == idx[2]) {
    FailNonPlanar(out, EstimateStatus::kInvalidInput, "plane points must be 3 distinct indices of the points");
    return false;
  }
  if (!R_init.allFinite() || !t_init.allFinite() || !n_init.allFinite() || !(n_init.norm() > 0.0) ||
      ratios_init.size() != n || !ratios_init.allFinite() ||
      !((R_init.transpose() * R_init - Mat3::Identity()).norm() < 1e-6)) {
    FailNonPlanar(out, EstimateStatus::kInvalidInput,
                  "initial R (a rotation), t_d, n* (nonzero) and ratios (one per point) must be finite");
    return false;
  }
  out->R = R_init;
  out->t_d = t_init;
  out->n = n_init.normalized();
  out->ratios = ratios_init;
  for (int i = 0; i < 3; ++i) out->ratios(idx[i]) = 0.0;
  double rms = 0.0, mx = 0.0;
  st = ScaledReprojectionErrorPx(cam, out->n, out->ratios, out->R, out->t_d, s_ini, s_des, &rms, &mx);
  if (st != EstimateStatus::kOk) {
    FailNonPlanar(out, st, "the initial structure has a point behind a camera");
    return false;
  }
  out->reprojection_rms_px_linear = out->reprojection_rms_px_refined = rms;
  out->reprojection_max_px_linear = out->reprojection_max_px_refined = mx;
  out->status = EstimateStatus::kOk;
  return BundleAdjustInPlace(cam, s_ini, s_des, idx, opt, out);
}

// The in-front candidates of the unconstrained decomposition of G (the old route), completed with their depths.
void UnconstrainedStarts(const Camera& cam, const Mat3& G, const ImageVec& s_ini, const ImageVec& s_des,
                         const std::array<int, 3>& idx, std::vector<Candidate>* starts) {
  ImageVec pk(6), pd(6);
  for (int i = 0; i < 3; ++i) {
    pk.segment<2>(2 * i) = s_ini.segment<2>(2 * idx[i]);
    pd.segment<2>(2 * i) = s_des.segment<2>(2 * idx[i]);
  }
  HomographyDecomposition dec;
  DecomposeHomography(cam, G, pk, pd, &dec);
  for (int k = 0; k < dec.num_candidates; ++k) {
    if (!dec.candidates[k].in_front) continue;
    Candidate c;
    c.R = dec.candidates[k].R;
    c.t_d = dec.candidates[k].t_d;
    c.n = dec.candidates[k].n;
    if (CompleteCandidate(cam, s_ini, s_des, idx, &c)) starts->push_back(c);
  }
}

// The start of one essential matrix E (m_i^T E m* = 0): the pose of the four (R, +-t) with the most points in
// front of both cameras (cv::recoverPose, which triangulates them), the plane Pi through the 3 triangulated plane
// points, t_d = t / d*, then the depths of the other points (CompleteCandidate). False when E gives none.
bool StartFromEssential(const Camera& cam, const ImageVec& s_ini, const ImageVec& s_des, const std::array<int, 3>& idx,
                        const std::vector<cv::Point2d>& des, const std::vector<cv::Point2d>& ini, const cv::Mat& E,
                        Candidate* c) {
  cv::Mat R_cv, t_cv, X;
  cv::Mat mask = cv::Mat::ones(static_cast<int>(des.size()), 1, CV_8U);
  if (cv::recoverPose(E, des, ini, cv::Mat::eye(3, 3, CV_64F), R_cv, t_cv, 1e6, mask, X) <= 0) return false;
  // OpenCV: X_i = R_cv X* + t_cv with |t_cv| = 1; X: 4 x n homogeneous points in F*.
  Mat3 Rcv;
  Vec3 tcv;
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) Rcv(r, k) = R_cv.at<double>(r, k);
    tcv(r) = t_cv.at<double>(r, 0);
  }
  Vec3 P[3];
  for (int i = 0; i < 3; ++i) {
    for (int r = 0; r < 3; ++r) P[i](r) = X.at<double>(r, idx[i]) / X.at<double>(3, idx[i]);
  }
  Vec3 nn = (P[1] - P[0]).cross(P[2] - P[0]);
  if (!(nn.norm() > 0.0) || !nn.allFinite()) return false;
  nn.normalize();
  double d = nn.dot(P[0]);  // Pi: n^T X* = d, d > 0
  if (d < 0.0) {
    nn = -nn;
    d = -d;
  }
  if (!(d > 0.0)) return false;
  c->R = Rcv.transpose();  // ours: X* = R X_i + t, so R = R_cv^T, t = -R_cv^T t_cv
  c->t_d = -Rcv.transpose() * tcv / d;
  c->n = nn;
  return CompleteCandidate(cam, s_ini, s_des, idx, c);
}

// Starts from the calibrated two-view geometry of all the points, independent of the plane homography: the
// essential matrix of the normalised points by the 8-point algorithm projected on the essential matrices
// (singular values 1, 1, 0), and by the 5-point algorithm in RANSAC (cv::findEssentialMat, threshold 1 px; its
// random generator has a fixed seed, so the result is deterministic). With noise the 8-point F of the
// fundamental route can put the epipole far from the true one (inside the image for an epipole near infinity):
// no decomposition constrained to it has the plane points in front (71 of 1474 generated non-planar cases with
// 0.5 px noise and exact intrinsics were refused so), and its G shares the wrong epipole (from its candidates
// alone 11 of the 1474 ended more than 3 px off the measured initial image, one 168 deg off). With these starts
// none is refused and none ends 3 px off. (LMedS is no use here: with 9 points the median of the residuals of a
// 5-point sample is 0.)
void EssentialStarts(const Camera& cam, const ImageVec& s_ini, const ImageVec& s_des, const std::array<int, 3>& idx,
                     std::vector<Candidate>* starts) {
  const int n = static_cast<int>(s_ini.size() / 2);
  std::vector<cv::Point2d> des(n), ini(n);
  for (int j = 0; j < n; ++j) {
    const Vec3 md = Normalised(cam, s_des(2 * j), s_des(2 * j + 1));
    const Vec3 mi = Normalised(cam, s_ini(2 * j), s_ini(2 * j + 1));
    des[j] = cv::Point2d(md.x(), md.y());
    ini[j] = cv::Point2d(mi.x(), mi.y());
  }
  std::vector<cv::Mat> Es;
  try {
    const cv::Mat F8 = cv::findFundamentalMat(des, ini, cv::FM_8POINT);
    if (F8.rows == 3 && F8.cols == 3) {
      cv::Mat w, u, vt;
      cv::SVD::compute(F8, w, u, vt);
      Es.push_back(u * cv::Mat::diag((cv::Mat_<double>(3, 1) << 1.0, 1.0, 0.0)) * vt);
    }
    const cv::Mat E5 = cv::findEssentialMat(des, ini, cv::Mat::eye(3, 3, CV_64F), cv::RANSAC, 0.999, 1.0 / cam.au);
    for (int b = 0; E5.cols == 3 && b + 3 <= E5.rows; b += 3) Es.push_back(E5.rowRange(b, b + 3).clone());
    for (const cv::Mat& E : Es) {
      Candidate c;
      if (StartFromEssential(cam, s_ini, s_des, idx, des, ini, E, &c)) starts->push_back(c);
    }
  } catch (const std::exception&) {
    // No essential matrix (a degenerate configuration): no start from this route.
  }
}

// Step 2 from every start. The first result from a constrained start is the reference (consistent with the
// epipole of F at its start); a later start replaces it only when it fits better by more than
// opt.other_start_gain_px: with a short baseline and wrong intrinsics the wrong twin of the structure can fit
// slightly better. Without a constrained start the best of the others is taken. False (out unchanged but for
// its status and message) when the bundle adjustment ran from no start.
bool RefineFromStarts(const Camera& cam, const ImageVec& s_ini, const ImageVec& s_des, const std::array<int, 3>& idx,
                      const NonPlanarOptions& opt, const std::vector<Candidate>& starts, size_t constrained_starts,
                      NonPlanarReconstruction* out) {
  NonPlanarReconstruction best_out = *out;
  bool any = false;
  for (size_t k = 0; k < starts.size(); ++k) {
    const Candidate& c = starts[k];
    NonPlanarReconstruction trial = *out;
    trial.R = c.R;
    trial.t_d = c.t_d;
    trial.n = c.n;
    trial.ratios = c.ratios;
    trial.reprojection_rms_px_refined = c.rms;
    trial.reprojection_max_px_refined = c.max;
    const bool ok = BundleAdjustInPlace(cam, s_ini, s_des, idx, opt, &trial);
    if (!ok && trial.status != EstimateStatus::kNotConverged) continue;
    const bool reference = k < constrained_starts || !any;
    const double bar = best_out.reprojection_rms_px_refined - (reference ? 0.0 : opt.other_start_gain_px);
    if (!any || trial.reprojection_rms_px_refined < bar) {
      best_out = trial;
      any = true;
    }
  }
  if (!any || !(best_out.reprojection_rms_px_refined <= out->reprojection_rms_px_linear)) {
    out->status = EstimateStatus::kNotConverged;  // keep the linear step
    out->message = "the bundle adjustment did not run from any start";
    return false;
  }
  best_out.reprojection_rms_px_linear = out->reprojection_rms_px_linear;
  best_out.reprojection_max_px_linear = out->reprojection_max_px_linear;
  *out = best_out;
  return out->status == EstimateStatus::kOk;
}

bool ReconstructNonPlanarImpl(const Camera& cam, const ImageVec& s_ini, const ImageVec& s_des,
                              const std::array<int, 3>& idx, const NonPlanarOptions& opt,
                              NonPlanarReconstruction* out) {
  *out = NonPlanarReconstruction{};
  std::string err;
  if (!opt.IsValid(&err)) {
    FailNonPlanar(out, EstimateStatus::kInvalidInput, "options: " + err);
    return false;
  }
  FundamentalHomographyEstimate f;
  // The route's kNotConverged keeps its best (G, e'), consistent (F = [e']x G): go on from it.
  if (!EstimatePlaneHomographyFromFundamental(cam, s_ini, s_des, idx, opt.route, &f) &&
      f.status != EstimateStatus::kNotConverged) {
    FailNonPlanar(out, f.status, "plane homography from the fundamental matrix: " + f.message);
    return false;
  }
  out->F = f.F;
  out->epipole_measured = f.epipole_current;
  Vec3 e_hat = cam.K().inverse() * f.epipole_current;  // A-hat^{-1} e'
  if (!(e_hat.norm() > 0.0)) {
    FailNonPlanar(out, EstimateStatus::kRankDeficient, "the epipole is zero");
    return false;
  }
  e_hat.normalize();
  // The starts: the twisted pair constrained to the epipole (step 1), then the unconstrained decomposition of
  // G and the essential matrix's pose (starts of step 2 only, unless no constrained candidate exists).
  std::vector<Candidate> starts;
  for (double sign : {1.0, -1.0}) {
    Candidate c;
    if (ConstrainedDecomposition(cam, sign * f.H, e_hat, s_ini, s_des, idx, &c)) starts.push_back(c);
  }
  const size_t constrained_starts = starts.size();
  UnconstrainedStarts(cam, f.G, s_ini, s_des, idx, &starts);
  EssentialStarts(cam, s_ini, s_des, idx, &starts);
  // The linear result: the better constrained candidate (fewest clamped points, then the smaller error); when
  // neither has the plane points in front of both cameras, the better of the other starts.
  const size_t first = constrained_starts > 0 ? 0 : constrained_starts;
  const size_t last = constrained_starts > 0 ? constrained_starts : starts.size();
  if (first == last) {
    FailNonPlanar(out, EstimateStatus::kBehindCamera,
                  "no decomposition constrained to the epipole, of the plane homography or of the essential matrix "
                  "has the plane points in front of both cameras");
    return false;
  }
  size_t best = first;
  for (size_t k = first + 1; k < last; ++k) {
    if (starts[k].BetterThan(starts[best])) best = k;
  }
  out->R = starts[best].R;
  out->t_d = starts[best].t_d;
  out->n = starts[best].n;
  out->ratios = starts[best].ratios;
  out->reprojection_rms_px_linear = out->reprojection_rms_px_refined = starts[best].rms;
  out->reprojection_max_px_linear = out->reprojection_max_px_refined = starts[best].max;
  out->status = EstimateStatus::kOk;
  if (!opt.refine) return true;
  return RefineFromStarts(cam, s_ini, s_des, idx, opt, starts, constrained_starts, out);
}

}  // namespace

bool ReconstructNonPlanar(const Camera& cam, const ImageVec& s_ini, const ImageVec& s_des,
                          const std::array<int, 3>& plane_points, const NonPlanarOptions& opt,
                          NonPlanarReconstruction* out) {
  return CatchAll(out, FailNonPlanar,
                  [&] { return ReconstructNonPlanarImpl(cam, s_ini, s_des, plane_points, opt, out); });
}

bool RefineNonPlanar(const Camera& cam, const ImageVec& s_ini, const ImageVec& s_des,
                     const std::array<int, 3>& plane_points, const NonPlanarOptions& opt, const Mat3& R_init,
                     const Vec3& t_d_init, const Vec3& n_init, const PointVec& ratios_init,
                     NonPlanarReconstruction* out) {
  return CatchAll(out, FailNonPlanar, [&] {
    return RefineNonPlanarImpl(cam, s_ini, s_des, plane_points, opt, R_init, t_d_init, n_init, ratios_init, out);
  });
}

}  // namespace vsplan
