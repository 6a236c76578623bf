#include "estimators/homography.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <cmath>
#include <exception>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <sstream>
#include <vector>

#include "core/geometry.h"
#include "estimators/ceres_util.h"

namespace vsplan {
namespace {

using estimators_internal::SolveRefinement;

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

Vec3 Hom(const ImageVec& s, int j) { return Vec3(s(2 * j), s(2 * j + 1), 1.0); }

// Hartley normalisation of a point set: q = T p, centroid at 0, mean distance sqrt(2); *scale = T(0,0).
Mat3 Normaliser(const ImageVec& s, double* scale) {
  const int n = static_cast<int>(s.size() / 2);
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (int j = 0; j < n; ++j) c += s.segment<2>(2 * j);
  c /= n;
  double md = 0.0;
  for (int j = 0; j < n; ++j) md += (s.segment<2>(2 * j) - c).norm();
  md /= n;
  const double k = md > 0.0 ? std::sqrt(2.0) / md : 1.0;
  Mat3 T;
  T << k, 0.0, -k * c.x(), 0.0, k, -k * c.y(), 0.0, 0.0, 1.0;
  *scale = k;
  return T;
}

Mat3 InverseSimilarity(const Mat3& T) {
  const double k = T(0, 0);
  Mat3 Ti;
  Ti << 1.0 / k, 0.0, -T(0, 2) / k, 0.0, 1.0 / k, -T(1, 2) / k, 0.0, 0.0, 1.0;
  return Ti;
}

// Adjugate (transposed cofactor matrix): proportional to the inverse, defined for any matrix.
Mat3 Adjugate(const Mat3& G) {
  Mat3 adj;
  adj.row(0) = G.col(1).cross(G.col(2)).transpose();
  adj.row(1) = G.col(2).cross(G.col(0)).transpose();
  adj.row(2) = G.col(0).cross(G.col(1)).transpose();
  return adj;
}

// Row-major 9-vector <-> matrix (the Ceres parameter block).
void ToParams(const Mat3& G, double* g) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) g[3 * r + c] = G(r, c);
}
Mat3 FromParams(const double* g) {
  Mat3 G;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) G(r, c) = g[3 * r + c];
  return G;
}

ImageVec Subset(const ImageVec& s, const std::array<int, 3>& idx) {
  ImageVec out(6);
  for (int i = 0; i < 3; ++i) out.segment<2>(2 * i) = s.segment<2>(2 * idx[i]);
  return out;
}

// Symmetric transfer residual (4, px) of one match in Hartley-normalised coordinates: G_n q* -> q_k and
// adj(G_n) q_k -> q*, each divided by its image's normalisation scale to come back to pixels.
struct SymmetricTransferResidual {
  SymmetricTransferResidual(const Vec3& q_des, const Vec3& q_cur, double k_des, double k_cur)
      : qd_(q_des), qc_(q_cur), kd_(k_des), kc_(k_cur) {}
  template <typename T>
  bool operator()(const T* const g, T* r) const {
    T f[3], b[3];
    for (int i = 0; i < 3; ++i) f[i] = g[3 * i] * qd_(0) + g[3 * i + 1] * qd_(1) + g[3 * i + 2] * qd_(2);
    // adj(G) rows: cross products of the columns of G.
    const T c0[3] = {g[0], g[3], g[6]}, c1[3] = {g[1], g[4], g[7]}, c2[3] = {g[2], g[5], g[8]};
    const T a0[3] = {c1[1] * c2[2] - c1[2] * c2[1], c1[2] * c2[0] - c1[0] * c2[2], c1[0] * c2[1] - c1[1] * c2[0]};
    const T a1[3] = {c2[1] * c0[2] - c2[2] * c0[1], c2[2] * c0[0] - c2[0] * c0[2], c2[0] * c0[1] - c2[1] * c0[0]};
    const T a2[3] = {c0[1] * c1[2] - c0[2] * c1[1], c0[2] * c1[0] - c0[0] * c1[2], c0[0] * c1[1] - c0[1] * c1[0]};
    b[0] = a0[0] * qc_(0) + a0[1] * qc_(1) + a0[2] * qc_(2);
    b[1] = a1[0] * qc_(0) + a1[1] * qc_(1) + a1[2] * qc_(2);
    b[2] = a2[0] * qc_(0) + a2[1] * qc_(1) + a2[2] * qc_(2);
    if (!(ceres::abs(f[2]) > T(1e-14)) || !(ceres::abs(b[2]) > T(1e-14))) return false;
    r[0] = (f[0] / f[2] - qc_(0)) / kc_;
    r[1] = (f[1] / f[2] - qc_(1)) / kc_;
    r[2] = (b[0] / b[2] - qd_(0)) / kd_;
    r[3] = (b[1] / b[2] - qd_(1)) / kd_;
    return true;
  }
  Vec3 qd_, qc_;
  double kd_, kc_;
};

// Sampson epipolar distance (1, px) of one match for F_n = [e_n]x G_n in normalised coordinates; the gradient
// of q_k^T F_n q* with respect to the pixels is k_cur (F_n q*)_{1,2} and k_des (F_n^T q_k)_{1,2}.
struct SampsonResidual {
  SampsonResidual(const Vec3& q_des, const Vec3& q_cur, double k_des, double k_cur)
      : qd_(q_des), qc_(q_cur), kd_(k_des), kc_(k_cur) {}
  template <typename T>
  bool operator()(const T* const g, const T* const e, T* r) const {
    const T E[3][3] = {{T(0), -e[2], e[1]}, {e[2], T(0), -e[0]}, {-e[1], e[0], T(0)}};
    T F[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) F[i][j] = E[i][0] * g[j] + E[i][1] * g[3 + j] + E[i][2] * g[6 + j];
    T Fq[3], Ftq[3];
    for (int i = 0; i < 3; ++i) {
      Fq[i] = F[i][0] * qd_(0) + F[i][1] * qd_(1) + F[i][2] * qd_(2);
      Ftq[i] = F[0][i] * qc_(0) + F[1][i] * qc_(1) + F[2][i] * qc_(2);
    }
    const T num = qc_(0) * Fq[0] + qc_(1) * Fq[1] + qc_(2) * Fq[2];
    const T den = kc_ * kc_ * (Fq[0] * Fq[0] + Fq[1] * Fq[1]) + kd_ * kd_ * (Ftq[0] * Ftq[0] + Ftq[1] * Ftq[1]);
    if (!(den > T(1e-300))) return false;
    r[0] = num / sqrt(den);
    return true;
  }
  Vec3 qd_, qc_;
  double kd_, kc_;
};


// Singular values (decreasing) of the centred image points.
Eigen::Vector2d ImageSpread(const ImageVec& s) {
  const int n = static_cast<int>(s.size() / 2);
  Eigen::Matrix<double, 2, Eigen::Dynamic> P(2, n);
  for (int j = 0; j < n; ++j) P.col(j) = s.segment<2>(2 * j);
  const Eigen::Vector2d c = P.rowwise().mean();
  P.colwise() -= c;
  return Eigen::JacobiSVD<Eigen::Matrix<double, 2, Eigen::Dynamic>>(P).singularValues();
}

int DistinctPoints(const ImageVec& s, double tol) {
  const int n = static_cast<int>(s.size() / 2);
  int distinct = 0;
  for (int j = 0; j < n; ++j) {
    bool dup = false;
    for (int i = 0; i < j && !dup; ++i) dup = (s.segment<2>(2 * i) - s.segment<2>(2 * j)).norm() <= tol;
    if (!dup) ++distinct;
  }
  return distinct;
}

// Rank of the normalised linear system (rows of the DLT or of the 8-point algorithm): count of singular values
// above tol times the largest.
int NumericalRank(const Eigen::MatrixXd& M, double tol) {
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(M).singularValues();
  int r = 0;
  for (int i = 0; i < sv.size(); ++i) r += sv(i) > tol * sv(0) ? 1 : 0;
  return r;
}

template <class Out>
void Fail(Out* out, EstimateStatus s, const std::string& msg) {
  out->status = s;
  out->message = msg;
  out->G = Mat3::Identity();
  out->H = Mat3::Identity();
}

// Checks common to both estimators: camera, sizes, count, finiteness. n_min: minimum number of matches.
template <class Out>
bool CheckBasics(const Camera& cam, const ImageVec& s_cur, const ImageVec& s_des, int n_min, const char* what,
                 Out* out) {
  std::string err;
  if (!cam.IsValid(&err)) {
    Fail(out, EstimateStatus::kInvalidInput, "camera: " + err);
    return false;
  }
  if (s_cur.size() != s_des.size() || s_cur.size() % 2 != 0) {
    std::ostringstream os;
    os << "current and desired images must have the same even size, got " << s_cur.size() << " and " << s_des.size();
    Fail(out, EstimateStatus::kInvalidInput, os.str());
    return false;
  }
  const int n = static_cast<int>(s_cur.size() / 2);
  if (n < n_min) {
    Fail(out, EstimateStatus::kTooFewPoints,
         std::string(what) + " needs >= " + std::to_string(n_min) + " matches, got " + std::to_string(n));
    return false;
  }
  if (!s_cur.allFinite() || !s_des.allFinite()) {
    Fail(out, EstimateStatus::kInvalidInput, "image points must be finite");
    return false;
  }
  return true;
}

bool CheckHomographyInput(const Camera& cam, const ImageVec& s_cur, const ImageVec& s_des, const HomographyOptions& opt,
                          HomographyEstimate* out) {
  if (!CheckBasics(cam, s_cur, s_des, 4, "homography", out)) return false;
  const int n = static_cast<int>(s_cur.size() / 2);
  for (const ImageVec* s : {&s_des, &s_cur}) {
    const char* which = s == &s_des ? "desired" : "current";
    const Eigen::Vector2d sv = ImageSpread(*s);
    if (!(sv(0) > 0.0) || sv(1) <= opt.collinear_tol * sv(0)) {
      Fail(out, EstimateStatus::kCollinear, std::string(which) + " image points are collinear");
      return false;
    }
    if (DistinctPoints(*s, 1e-9 * sv(0)) < 4) {
      Fail(out, EstimateStatus::kRankDeficient,
           std::string("fewer than 4 distinct points in the ") + which + " image (duplicated points)");
      return false;
    }
  }
  // DLT system on normalised points: rank 8 needed (fails e.g. with 3 collinear points out of 4).
  double kd, kc;
  const Mat3 Td = Normaliser(s_des, &kd), Tc = Normaliser(s_cur, &kc);
  Eigen::MatrixXd M(2 * n, 9);
  for (int j = 0; j < n; ++j) {
    const Vec3 a = Td * Hom(s_des, j), b = Tc * Hom(s_cur, j);
    M.row(2 * j) << 0, 0, 0, -a.transpose(), b.y() * a.transpose();
    M.row(2 * j + 1) << a.transpose(), 0, 0, 0, -b.x() * a.transpose();
  }
  if (NumericalRank(M, opt.rank_tol) < 8) {
    Fail(out, EstimateStatus::kRankDeficient,
         "the homography DLT system has rank < 8 (three collinear points among four, or duplicates)");
    return false;
  }
  return true;
}

// Ceres on the symmetric transfer error, from out->G; on success out->G/H replaced by the refined estimate.
bool RefineInPlace(const Camera& cam, const ImageVec& s_cur, const ImageVec& s_des, const HomographyOptions& opt,
                   HomographyEstimate* out) {
  const int n = static_cast<int>(s_cur.size() / 2);
  double kd, kc;
  const Mat3 Td = Normaliser(s_des, &kd), Tc = Normaliser(s_cur, &kc);
  Mat3 Gn = Tc * out->G * InverseSimilarity(Td);
  Gn /= Gn.norm();
  double g[9];
  ToParams(Gn, g);
  auto build = [&](ceres::Problem* problem) {
    for (int j = 0; j < n; ++j) {
      problem->AddResidualBlock(new ceres::AutoDiffCostFunction<SymmetricTransferResidual, 4, 9>(
                                    new SymmetricTransferResidual(Td * Hom(s_des, j), Tc * Hom(s_cur, j), kd, kc)),
                                nullptr, g);
    }
    problem->SetManifold(g, new ceres::SphereManifold<9>());  // ||G_n||_F = 1 fixes the scale: 8 DOF
  };
  auto accept = [&](bool improved) {
    if (improved) {
      Mat3 G, H;
      std::string msg;
      const Mat3 Gp = InverseSimilarity(Tc) * FromParams(g) * Td;
      if (NormaliseHomography(cam, Gp, s_des, &G, &H, &msg) == EstimateStatus::kOk) {
        out->G = G;
        out->H = H;
      }
    }
    out->transfer_rms_px_refined = SymmetricTransferRmsPx(out->G, s_cur, s_des);
  };
  return SolveRefinement(opt.max_iterations, out, build, accept);
}

// ---- fundamental-matrix route ----

bool CheckFundamentalInput(const Camera& cam, const ImageVec& s_cur, const ImageVec& s_des,
                           const std::array<int, 3>& idx, const HomographyOptions& opt,
                           FundamentalHomographyEstimate* out) {
  if (!CheckBasics(cam, s_cur, s_des, 8, "the fundamental-matrix route (3 plane points + >= 5 others)", out)) {
    return false;
  }
  const int n = static_cast<int>(s_cur.size() / 2);
  for (int i = 0; i < 3; ++i) {
    if (idx[i] < 0 || idx[i] >= n || idx[i] == idx[(i + 1) % 3]) {
      Fail(out, EstimateStatus::kInvalidInput, "plane_points must be 3 distinct indices in [0, n)");
      return false;
    }
  }
  for (const ImageVec* s : {&s_des, &s_cur}) {
    const Eigen::Vector2d sv = ImageSpread(Subset(*s, idx));
    if (!(sv(0) > 0.0) || sv(1) <= opt.collinear_tol * sv(0)) {
      Fail(out, EstimateStatus::kCollinear,
           std::string("the 3 plane points are collinear in the ") + (s == &s_des ? "desired" : "current") + " image");
      return false;
    }
  }
  double kd, kc;
  const Mat3 Td = Normaliser(s_des, &kd), Tc = Normaliser(s_cur, &kc);
  Eigen::MatrixXd M(n, 9);
  for (int j = 0; j < n; ++j) {
    const Vec3 a = Td * Hom(s_des, j), b = Tc * Hom(s_cur, j);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) M(j, 3 * r + c) = b(r) * a(c);
  }
  if (NumericalRank(M, opt.rank_tol) < 8) {
    Fail(out, EstimateStatus::kRankDeficient,
         "the 8-point system has rank < 8 (all points coplanar, no translation, or duplicated points)");
    return false;
  }
  return true;
}

// Fills the RMS and cost fields of the fundamental route for (G, e) in pixels; returns the cost.
struct RouteStats {
  double transfer_rms, epipolar_rms, cost;
};
RouteStats ComputeRouteStats(const Mat3& G, const Vec3& e, const ImageVec& s_cur, const ImageVec& s_des,
                             const std::array<int, 3>& idx) {
  const int n = static_cast<int>(s_cur.size() / 2);
  const Mat3 F = Skew(e) * G;
  double sampson2 = 0.0;
  for (int j = 0; j < n; ++j) {
    const Vec3 p = Hom(s_des, j), q = Hom(s_cur, j);
    const Vec3 Fp = F * p, Ftq = F.transpose() * q;
    const double num = q.dot(Fp);
    const double den = Fp.head<2>().squaredNorm() + Ftq.head<2>().squaredNorm();
    sampson2 += den > 0.0 ? num * num / den : std::numeric_limits<double>::infinity();
  }
  const double tr = SymmetricTransferRmsPx(G, Subset(s_cur, idx), Subset(s_des, idx));
  RouteStats st;
  st.transfer_rms = tr;
  st.epipolar_rms = std::sqrt(sampson2 / n);
  st.cost = tr * tr * 2.0 * 3.0 + sampson2;
  return st;
}

// Sets out->G, H, F, epipole and the given stats fields from a pixel (G, e).
bool StoreRoute(const Camera& cam, const Mat3& G_any, const Vec3& e_any, const ImageVec& s_cur, const ImageVec& s_des,
                const std::array<int, 3>& idx, bool refined, FundamentalHomographyEstimate* out) {
  Mat3 G, H;
  std::string msg;
  const EstimateStatus st = NormaliseHomography(cam, G_any, Subset(s_des, idx), &G, &H, &msg);
  if (st != EstimateStatus::kOk) {
    Fail(out, st, "plane homography: " + msg);
    return false;
  }
  const Vec3 e = e_any.normalized();
  Mat3 F = Skew(e) * G;
  F /= F.norm();
  if (!G.allFinite() || !e.allFinite() || !F.allFinite()) {
    Fail(out, EstimateStatus::kRankDeficient, "plane homography or epipole not finite");
    return false;
  }
  out->G = G;
  out->H = H;
  out->F = F;
  out->epipole_current = e;
  const RouteStats rs = ComputeRouteStats(G, e, s_cur, s_des, idx);
  if (refined) {
    out->transfer_rms_px_refined = rs.transfer_rms;
    out->epipolar_rms_px_refined = rs.epipolar_rms;
    out->cost_refined = rs.cost;
  } else {
    out->transfer_rms_px_linear = out->transfer_rms_px_refined = rs.transfer_rms;
    out->epipolar_rms_px_linear = out->epipolar_rms_px_refined = rs.epipolar_rms;
    out->cost_linear = out->cost_refined = rs.cost;
  }
  return true;
}

bool RefineRouteInPlace(const Camera& cam, const ImageVec& s_cur, const ImageVec& s_des, const std::array<int, 3>& idx,
                        const HomographyOptions& opt, FundamentalHomographyEstimate* out) {
  const int n = static_cast<int>(s_cur.size() / 2);
  double kd, kc;
  const Mat3 Td = Normaliser(s_des, &kd), Tc = Normaliser(s_cur, &kc);
  Mat3 Gn = Tc * out->G * InverseSimilarity(Td);
  Gn /= Gn.norm();
  Vec3 en = Tc * out->epipole_current;
  en.normalize();
  double g[9], e[3] = {en.x(), en.y(), en.z()};
  ToParams(Gn, g);
  auto build = [&](ceres::Problem* problem) {
    for (int i = 0; i < 3; ++i) {
      const int j = idx[i];
      problem->AddResidualBlock(new ceres::AutoDiffCostFunction<SymmetricTransferResidual, 4, 9>(
                                    new SymmetricTransferResidual(Td * Hom(s_des, j), Tc * Hom(s_cur, j), kd, kc)),
                                nullptr, g);
    }
    for (int j = 0; j < n; ++j) {
      problem->AddResidualBlock(new ceres::AutoDiffCostFunction<SampsonResidual, 1, 9, 3>(
                                    new SampsonResidual(Td * Hom(s_des, j), Tc * Hom(s_cur, j), kd, kc)),
                                nullptr, g, e);
    }
    problem->SetManifold(g, new ceres::SphereManifold<9>());
    problem->SetManifold(e, new ceres::SphereManifold<3>());
  };
  auto accept = [&](bool improved) {
    if (!improved) return;
    const Mat3 G = InverseSimilarity(Tc) * FromParams(g) * Td;
    const Vec3 ep = InverseSimilarity(Tc) * Vec3(e[0], e[1], e[2]);
    FundamentalHomographyEstimate trial = *out;
    if (StoreRoute(cam, G, ep, s_cur, s_des, idx, true, &trial)) *out = trial;
  };
  return SolveRefinement(opt.max_iterations, out, build, accept);
}

}  // namespace

double SymmetricTransferRmsPx(const Mat3& G, const ImageVec& s_cur, const ImageVec& s_des) {
  const int n = static_cast<int>(s_cur.size() / 2);
  if (n == 0) return 0.0;
  const Mat3 Gi = Adjugate(G);
  double sum = 0.0;
  for (int j = 0; j < n; ++j) {
    const Vec3 f = G * Hom(s_des, j), b = Gi * Hom(s_cur, j);
    if (f.z() == 0.0 || b.z() == 0.0) return std::numeric_limits<double>::infinity();
    sum += (f.head<2>() / f.z() - s_cur.segment<2>(2 * j)).squaredNorm() +
           (b.head<2>() / b.z() - s_des.segment<2>(2 * j)).squaredNorm();
  }
  return std::sqrt(sum / (2.0 * n));
}

EstimateStatus NormaliseHomography(const Camera& cam, const Mat3& G_any, const ImageVec& s_des, Mat3* G, Mat3* H,
                                   std::string* message) {
  const Mat3 A = cam.K();
  const Mat3 Ai = A.inverse();
  Mat3 Hn = Ai * G_any * A;  // eq. (17): H = A^{-1} G A
  if (!Hn.allFinite()) {
    if (message) *message = "homography is not finite";
    return EstimateStatus::kRankDeficient;
  }
  const Vec3 sv = Eigen::JacobiSVD<Mat3>(Hn).singularValues();
  if (!(sv(0) > 0.0) || !(sv(2) > 1e-12 * sv(0))) {
    if (message) *message = "homography is singular";
    return EstimateStatus::kRankDeficient;
  }
  Hn /= sv(1);  // Euclidean scale: H = R^T (I - t_d n^T) has middle singular value 1
  // Sign: Z_k m_k = Z* H m* on Pi, so (H m*)_z = Z_k / Z* > 0 for every point in front of both cameras.
  const int n = static_cast<int>(s_des.size() / 2);
  int pos = 0, neg = 0;
  for (int j = 0; j < n; ++j) {
    const double z = (Hn * (Ai * Hom(s_des, j))).z();
    pos += z > 0.0 ? 1 : 0;
    neg += z < 0.0 ? 1 : 0;
  }
  if (neg > 0 && pos > 0) {
    if (message) {
      std::ostringstream os;
      os << std::min(pos, neg) << " of " << n << " points are behind one of the cameras (sign of Z_k / Z*)";
      *message = os.str();
    }
    return EstimateStatus::kBehindCamera;
  }
  if (pos + neg < n) {
    if (message) *message = "a point maps to infinity (Z_k / Z* = 0)";
    return EstimateStatus::kBehindCamera;
  }
  if (neg > 0) Hn = -Hn;
  *H = Hn;
  *G = A * Hn * Ai;
  return EstimateStatus::kOk;
}

namespace {

bool EstimateHomographyImpl(const Camera& cam, const ImageVec& s_cur, const ImageVec& s_des,
                            const HomographyOptions& opt, HomographyEstimate* out) {
  *out = HomographyEstimate{};
  if (!CheckHomographyInput(cam, s_cur, s_des, opt, out)) return false;
  const int n = static_cast<int>(s_cur.size() / 2);
  std::vector<cv::Point2d> des(n), cur(n);
  for (int j = 0; j < n; ++j) {
    des[j] = cv::Point2d(s_des(2 * j), s_des(2 * j + 1));
    cur[j] = cv::Point2d(s_cur(2 * j), s_cur(2 * j + 1));
  }
  Mat3 G0 = Mat3::Zero();
  try {
    const cv::Mat Hm = cv::findHomography(des, cur, 0);  // p_k ~ G p*: src = desired, dst = current
    if (Hm.rows != 3 || Hm.cols != 3 || Hm.type() != CV_64F) {
      Fail(out, EstimateStatus::kRankDeficient, "cv::findHomography found no homography");
      return false;
    }
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) G0(r, c) = Hm.at<double>(r, c);
  } catch (const std::exception& e) {  // cv::Exception derives from std::exception
    Fail(out, EstimateStatus::kRankDeficient, std::string("cv::findHomography threw: ") + e.what());
    return false;
  }
  std::string msg;
  const EstimateStatus st = NormaliseHomography(cam, G0, s_des, &out->G, &out->H, &msg);
  if (st != EstimateStatus::kOk) {
    Fail(out, st, msg);
    return false;
  }
  out->status = EstimateStatus::kOk;
  out->transfer_rms_px_linear = out->transfer_rms_px_refined = SymmetricTransferRmsPx(out->G, s_cur, s_des);
  if (opt.refine) return RefineInPlace(cam, s_cur, s_des, opt, out);
  return true;
}

bool RefineHomographyImpl(const Camera& cam, const ImageVec& s_cur, const ImageVec& s_des, const HomographyOptions& opt,
                          const Mat3& G_init, HomographyEstimate* out) {
  *out = HomographyEstimate{};
  if (!CheckHomographyInput(cam, s_cur, s_des, opt, out)) return false;
  std::string msg;
  const EstimateStatus st = NormaliseHomography(cam, G_init, s_des, &out->G, &out->H, &msg);
  if (st != EstimateStatus::kOk) {
    Fail(out, st, "initial homography: " + msg);
    return false;
  }
  out->status = EstimateStatus::kOk;
  out->transfer_rms_px_linear = out->transfer_rms_px_refined = SymmetricTransferRmsPx(out->G, s_cur, s_des);
  return RefineInPlace(cam, s_cur, s_des, opt, out);
}

bool EstimatePlaneHomographyFromFundamentalImpl(const Camera& cam, const ImageVec& s_cur, const ImageVec& s_des,
                                                const std::array<int, 3>& idx, const HomographyOptions& opt,
                                                FundamentalHomographyEstimate* out) {
  *out = FundamentalHomographyEstimate{};
  if (!CheckFundamentalInput(cam, s_cur, s_des, idx, opt, out)) return false;
  const int n = static_cast<int>(s_cur.size() / 2);
  std::vector<cv::Point2d> des(n), cur(n);
  for (int j = 0; j < n; ++j) {
    des[j] = cv::Point2d(s_des(2 * j), s_des(2 * j + 1));
    cur[j] = cv::Point2d(s_cur(2 * j), s_cur(2 * j + 1));
  }
  Mat3 F = Mat3::Zero();
  try {
    const cv::Mat Fm = cv::findFundamentalMat(des, cur, cv::FM_8POINT);  // cur^T F des = 0
    if (Fm.rows != 3 || Fm.cols != 3 || Fm.type() != CV_64F) {
      Fail(out, EstimateStatus::kRankDeficient, "cv::findFundamentalMat found no fundamental matrix");
      return false;
    }
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) F(r, c) = Fm.at<double>(r, c);
  } catch (const std::exception& e) {
    Fail(out, EstimateStatus::kRankDeficient, std::string("cv::findFundamentalMat threw: ") + e.what());
    return false;
  }
  if (!F.allFinite() || !(F.norm() > 0.0)) {
    Fail(out, EstimateStatus::kRankDeficient, "fundamental matrix is not finite or zero");
    return false;
  }
  // Plane homography compatible with F (Hartley-Zisserman 13.6), in normalised coordinates:
  // G_n = [e]x F_n + e v^T, v from q_i x G_n q*_i = 0 at the 3 plane points, i.e. v^T q*_i = b_i with
  // b_i = -(q_i x [e]x F_n q*_i) . (q_i x e) / ||q_i x e||^2.
  double kd, kc;
  const Mat3 Td = Normaliser(s_des, &kd), Tc = Normaliser(s_cur, &kc);
  const Mat3 Fn = InverseSimilarity(Tc).transpose() * F * InverseSimilarity(Td);
  const Vec3 e = Eigen::JacobiSVD<Mat3>(Fn, Eigen::ComputeFullU).matrixU().col(2);  // Fn^T e = 0
  const Mat3 An = Skew(e) * Fn;
  Mat3 Q;
  Vec3 b;
  for (int i = 0; i < 3; ++i) {
    const Vec3 qd = Td * Hom(s_des, idx[i]), qc = Tc * Hom(s_cur, idx[i]);
    const Vec3 c = qc.cross(e);
    if (!(c.norm() > 1e-12 * qc.norm())) {
      Fail(out, EstimateStatus::kRankDeficient, "a plane point is at the epipole");
      return false;
    }
    b(i) = -qc.cross(An * qd).dot(c) / c.squaredNorm();
    Q.row(i) = qd.transpose();
  }
  const Eigen::FullPivLU<Mat3> lu(Q);
  if (!lu.isInvertible()) {
    Fail(out, EstimateStatus::kCollinear, "the 3 plane points are collinear");
    return false;
  }
  const Vec3 v = lu.solve(b);
  const Mat3 Gn = An + e * v.transpose();
  const Mat3 G = InverseSimilarity(Tc) * Gn * Td;
  const Vec3 ep = InverseSimilarity(Tc) * e;
  if (!StoreRoute(cam, G, ep, s_cur, s_des, idx, false, out)) return false;
  out->status = EstimateStatus::kOk;
  if (opt.refine) return RefineRouteInPlace(cam, s_cur, s_des, idx, opt, out);
  return true;
}

bool RefinePlaneHomographyFromFundamentalImpl(const Camera& cam, const ImageVec& s_cur, const ImageVec& s_des,
                                              const std::array<int, 3>& idx, const HomographyOptions& opt,
                                              const Mat3& G_init, const Vec3& e_init,
                                              FundamentalHomographyEstimate* out) {
  *out = FundamentalHomographyEstimate{};
  if (!CheckFundamentalInput(cam, s_cur, s_des, idx, opt, out)) return false;
  if (!G_init.allFinite() || !e_init.allFinite() || !(e_init.norm() > 0.0)) {
    Fail(out, EstimateStatus::kInvalidInput, "initial homography and epipole must be finite, e != 0");
    return false;
  }
  if (!StoreRoute(cam, G_init, e_init, s_cur, s_des, idx, false, out)) return false;
  out->status = EstimateStatus::kOk;
  return RefineRouteInPlace(cam, s_cur, s_des, idx, opt, out);
}

}  // namespace

// Public entry points: no exception escapes (OpenCV and Ceres errors are also caught where they occur).
bool EstimateHomography(const Camera& cam, const ImageVec& s_cur, const ImageVec& s_des, const HomographyOptions& opt,
                        HomographyEstimate* out) {
  return CatchAll(out, Fail<HomographyEstimate>, [&] { return EstimateHomographyImpl(cam, s_cur, s_des, opt, out); });
}

bool RefineHomography(const Camera& cam, const ImageVec& s_cur, const ImageVec& s_des, const HomographyOptions& opt,
                      const Mat3& G_init, HomographyEstimate* out) {
  return CatchAll(out, Fail<HomographyEstimate>,
                  [&] { return RefineHomographyImpl(cam, s_cur, s_des, opt, G_init, out); });
}

bool EstimatePlaneHomographyFromFundamental(const Camera& cam, const ImageVec& s_cur, const ImageVec& s_des,
                                            const std::array<int, 3>& idx, const HomographyOptions& opt,
                                            FundamentalHomographyEstimate* out) {
  return CatchAll(out, Fail<FundamentalHomographyEstimate>,
                  [&] { return EstimatePlaneHomographyFromFundamentalImpl(cam, s_cur, s_des, idx, opt, out); });
}

bool RefinePlaneHomographyFromFundamental(const Camera& cam, const ImageVec& s_cur, const ImageVec& s_des,
                                          const std::array<int, 3>& idx, const HomographyOptions& opt,
                                          const Mat3& G_init, const Vec3& e_init, FundamentalHomographyEstimate* out) {
  return CatchAll(out, Fail<FundamentalHomographyEstimate>,
                  [&] { return RefinePlaneHomographyFromFundamentalImpl(cam, s_cur, s_des, idx, opt, G_init, e_init, out); });
}

}  // namespace vsplan
