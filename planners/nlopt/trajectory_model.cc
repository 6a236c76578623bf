#include "planners/nlopt/trajectory_model.h"

#include "core/joint_path.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <Eigen/LU>

namespace vsplan {
namespace nlopt_traj {

// ---------------------------------------------------------------------------------------------------------
void CubicBSplineBasis(int n, double s, double* B, double* dB) {
  constexpr int p = 3;
  const int spans = n - p;  // knot intervals of positive length
  s = std::min(1.0, std::max(0.0, s));
  auto knot = [&](int i) {
    if (i <= p) return 0.0;
    if (i >= n) return 1.0;
    return static_cast<double>(i - p) / spans;
  };
  // The span mu (p <= mu <= n - 1) with t_mu <= s < t_{mu+1}; s = 1 belongs to the last span.
  int mu = p + std::min(static_cast<int>(std::floor(s * spans)), spans - 1);
  while (mu > p && knot(mu) > s) --mu;
  while (mu < n - 1 && knot(mu + 1) <= s) ++mu;
  // Cox-de Boor in the triangular form (Piegl & Tiller, A2.2): N[r] = N_{mu-j+r, j} after stage j.
  double N[p + 1] = {1.0, 0.0, 0.0, 0.0}, N2[p] = {0.0, 0.0, 0.0};
  double left[p + 1] = {0.0}, right[p + 1] = {0.0};
  for (int j = 1; j <= p; ++j) {
    left[j] = s - knot(mu + 1 - j);
    right[j] = knot(mu + j) - s;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      const double den = right[r + 1] + left[j - r];
      const double temp = den > 0.0 ? N[r] / den : 0.0;
      N[r] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    N[j] = saved;
    if (j == p - 1) {
      for (int r = 0; r < p; ++r) N2[r] = N[r];  // N_{mu-2+r, 2}
    }
  }
  for (int i = 0; i < n; ++i) {
    B[i] = 0.0;
    if (dB != nullptr) dB[i] = 0.0;
  }
  for (int r = 0; r <= p; ++r) B[mu - p + r] = N[r];
  if (dB == nullptr) return;
  // dN_{i,3}/ds = 3 N_{i,2} / (t_{i+3} - t_i) - 3 N_{i+1,2} / (t_{i+4} - t_{i+1}).
  auto n2 = [&](int i) { return (i >= mu - 2 && i <= mu) ? N2[i - (mu - 2)] : 0.0; };
  for (int i = mu - p; i <= mu; ++i) {
    const double d1 = knot(i + 3) - knot(i), d2 = knot(i + 4) - knot(i + 1);
    double v = 0.0;
    if (d1 > 0.0) v += 3.0 * n2(i) / d1;
    if (d2 > 0.0) v -= 3.0 * n2(i + 1) / d2;
    dB[i] = v;
  }
}

const char* ToString(PathCost c) { return c == PathCost::kEnergy ? "energy" : "length"; }

bool FromString(const std::string& name, PathCost* c) {
  if (name == "length") {
    *c = PathCost::kLength;
  } else if (name == "energy") {
    *c = PathCost::kEnergy;
  } else {
    return false;
  }
  return true;
}

double Violation::MaxScaled() const {
  double v = std::max({0.0, image_px, 1e3 * depth_m, 1e2 * joint_fraction, 1e2 * jacobian_ratio});
  if (joint_path_broken) v = std::max(v, 100.0);
  return v;
}

std::string Violation::ToString() const {
  char buf[256];
  std::snprintf(buf, sizeof buf, "max violation %.3g px (image), %.3g m (depth)", std::max(0.0, image_px),
                std::max(0.0, depth_m));
  std::string s = buf;
  if (has_robot) {
    std::snprintf(buf, sizeof buf, ", %.3g (joints, fraction of range), %.3g (Jacobian ratio)%s",
                  std::max(0.0, joint_fraction), std::max(0.0, jacobian_ratio),
                  joint_path_broken ? ", joint path broken at a singular J" : "");
    s += buf;
  }
  if (truncated) s += "; the dense re-check stopped at the time limit";
  return s;
}

bool JointStep(const RobotModel& robot, const Joints& q, const Vector6d& Y, const Vector6d& dY, double* ratio,
               Joints* dq, double translation_scale) {
  // core/joint_path.h; a ratio at or below 1e-12 is a singular J.
  return JointPathStep(robot.CameraJacobian(q), Y, dY, 1e-12, translation_scale, dq, ratio) && *ratio > 1e-12;
}

// ---------------------------------------------------------------------------------------------------------
TrajectoryModel::TrajectoryModel(const PlanningProblem& problem, const ModelSettings& settings)
    : p_(problem), st_(settings) {
  image_ok_ = img_.Init(problem, &image_error_);
  K_ = std::max(2, st_.n_ctrl);
  m_ = std::max(1, st_.n_samples);
  r_ = std::max(1, (std::max(1, st_.min_fine_steps) + m_ - 1) / m_);
  if ((r_ * m_) % 2 != 0) ++r_;  // Simpson needs an even number of steps
  N_ = r_ * m_;
  n_ = problem.n_points();
  const bool robot = problem.robot != nullptr;
  if (st_.aggregate_per_sample) {
    per_sample_ = 2 + (robot ? 2 : 0);
    for (int j = 0; j < 2 * n_; ++j) img_index_.push_back(0);
    for (int j = 0; j < n_; ++j) depth_index_.push_back(1);
    for (int i = 0; i < 6; ++i) joint_index_.push_back(2);
    ratio_index_ = 3;
  } else {
    per_sample_ = 3 * n_ + (robot ? 7 : 0);
    for (int j = 0; j < 2 * n_; ++j) img_index_.push_back(j);
    for (int j = 0; j < n_; ++j) depth_index_.push_back(2 * n_ + j);
    for (int i = 0; i < 6; ++i) joint_index_.push_back(3 * n_ + i);
    ratio_index_ = 3 * n_ + 6;
  }
  Yi_ = img_.StartY();
  B_.resize(K_, N_ + 1);
  dB_.resize(K_, N_ + 1);
  std::vector<double> b(K_ + 2), db(K_ + 2);
  for (int k = 0; k <= N_; ++k) {
    CubicBSplineBasis(K_ + 2, static_cast<double>(k) / N_, b.data(), db.data());
    for (int j = 0; j < K_; ++j) {
      B_(j, k) = b[j + 1];
      dB_(j, k) = db[j + 1];
    }
  }
  simpson_w_.assign(N_ + 1, 0.0);
  for (int k = 0; k <= N_; ++k) {
    const double c = (k == 0 || k == N_) ? 1.0 : (k % 2 == 1 ? 4.0 : 2.0);
    simpson_w_[k] = c / (3.0 * N_);
  }
}

using CoeffMap = Eigen::Map<const Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>>;

double TrajectoryModel::Cost(const double* x, double* length, double* energy) const {
  const CoeffMap C(x, 6, K_);
  double L = 0.0, E = 0.0;
  for (int k = 0; k <= N_; ++k) {
    const Vector6d dY = -Yi_ + C * dB_.col(k);
    L += simpson_w_[k] * dY.norm();
    E += simpson_w_[k] * dY.squaredNorm();
  }
  if (length != nullptr) *length = L;
  if (energy != nullptr) *energy = E;
  if (st_.cost == PathCost::kEnergy) return E;
  // Length is flat along reparametrisations of one curve; the speed variance (0 at constant speed) picks the
  // uniform one, weighted by 1 / (2 ||Y_i||).
  double var = 0.0;
  for (int k = 0; k <= N_; ++k) {
    const double sp = (-Yi_ + C * dB_.col(k)).norm();
    var += simpson_w_[k] * (sp - L) * (sp - L);
  }
  return L + var / (2.0 * std::max(Yi_.norm(), 1e-9));
}

Vector6d TrajectoryModel::PathAt(const double* x, double s) const {
  const CoeffMap C(x, 6, K_);
  std::vector<double> b(K_ + 2);
  CubicBSplineBasis(K_ + 2, s, b.data(), nullptr);
  Vector6d Y = (1.0 - s) * Yi_;
  for (int j = 0; j < K_; ++j) Y += b[j + 1] * C.col(j);
  return Y;
}

void TrajectoryModel::Evaluate(const double* x, double pad, double* cost, double* g) const {
  const CoeffMap C(x, 6, K_);
  *cost = Cost(x);
  if (g == nullptr) return;

  const int nc = n_constraints();
  for (int i = 0; i < nc; ++i) g[i] = -std::numeric_limits<double>::infinity();
  const Camera& cam = p_.camera;
  const double cu = 0.5 * cam.width_px, cv = 0.5 * cam.height_px;
  const double hu = cu - st_.min_margin_px, hv = cv - st_.min_margin_px;  // > 0, checked by the planner
  const bool robot = p_.robot != nullptr;
  const double bq = 1.0 - 2.0 * st_.joint_margin;
  Joints q = p_.q_initial;
  bool broken = false;
  Vector6d Yprev = Yi_;
  ImageVec sk;
  PointVec Zk;
  for (int k = 1; k <= N_; ++k) {
    const int base = ((k - 1) / r_) * per_sample_;
    const double s = static_cast<double>(k) / N_;
    const Vector6d Y = (1.0 - s) * Yi_ + C * B_.col(k);
    if (k < N_) {
      // Depths below min_depth are projected at min_depth (known target): keeps the image finite; depth is its
      // own constraint.
      img_.Image(Y, &sk, &Zk, st_.min_depth_m, st_.min_depth_m);
      for (int j = 0; j < n_; ++j) {
        const double u = sk(2 * j), v = sk(2 * j + 1);
        const double gu = ((u - cu) * (u - cu) - hu * hu) / (2.0 * hu) + pad;
        const double gv = ((v - cv) * (v - cv) - hv * hv) / (2.0 * hv) + pad;
        const double gz = 1e3 * (st_.min_depth_m - Zk(j)) + pad;
        double& a = g[base + img_index_[2 * j]];
        a = std::max(a, gu);
        double& b = g[base + img_index_[2 * j + 1]];
        b = std::max(b, gv);
        double& z = g[base + depth_index_[j]];
        z = std::max(z, gz);
      }
    }
    if (robot) {
      double ratio = 0.0;
      if (!broken) {
        Joints dq;
        if (JointStep(*p_.robot, q, Yprev, Y - Yprev, &ratio, &dq, img_.TranslationScale())) {
          q += dq;
        } else {
          broken = true;  // q held from here on; the ratio constraint stays violated
          ratio = 0.0;
        }
      }
      const Joints qn = p_.robot->Normalise(q);
      for (int i = 0; i < 6; ++i) {
        const double gq = 100.0 * (qn(i) * qn(i) - bq * bq) / (4.0 * bq) + pad;
        double& a = g[base + joint_index_[i]];
        a = std::max(a, gq);
      }
      const double gr = 100.0 * (st_.min_jacobian_ratio - ratio) + pad;
      g[base + ratio_index_] = std::max(g[base + ratio_index_], gr);
    }
    Yprev = Y;
  }
  // Entries no fine pose reached (the image of the last sample when r = 1): inactive.
  for (int i = 0; i < nc; ++i) {
    if (g[i] == -std::numeric_limits<double>::infinity()) g[i] = -1.0;
  }
}

Violation TrajectoryModel::Output(const double* x, int n_poses, PlanResult* r, const Termination* termination) const {
  Violation v;
  v.has_robot = p_.robot != nullptr;
  v.image_px = v.depth_m = v.joint_fraction = v.jacobian_ratio = -std::numeric_limits<double>::infinity();
  r->poses_Y.clear();
  r->image_px.clear();
  r->depths.clear();
  r->joints.clear();
  // No forces here; bench/writers.cc (plan.csv) expects one entry per pose, so they are written as zeros.
  r->force_attractive.assign(n_poses + 1, Vector6d::Zero());
  r->force_visibility.assign(n_poses + 1, Vector6d::Zero());
  r->force_joints.assign(n_poses + 1, Vector6d::Zero());
  r->poses_Y.reserve(n_poses + 1);
  r->image_px.reserve(n_poses + 1, 2 * n_);
  r->depths.reserve(n_poses + 1, n_);
  const Camera& cam = p_.camera;
  Joints q = p_.q_initial;
  bool broken = false;
  for (int k = 0; k <= n_poses; ++k) {
    if (termination != nullptr && k % 64 == 0 && termination->TimeUp()) {
      v.truncated = true;
      for (auto* f : {&r->force_attractive, &r->force_visibility, &r->force_joints}) f->resize(k);
      break;
    }
    const double s = static_cast<double>(k) / n_poses;
    Vector6d Y = PathAt(x, s);
    if (k == n_poses) Y.setZero();  // already exactly 0 (c(1) = 0, (1 - 1) Y_i = 0); stated for the reader
    ImageVec img(2 * n_);
    PointVec Z(n_);
    img_.Image(Y, &img, &Z);
    for (int j = 0; j < n_; ++j) v.depth_m = std::max(v.depth_m, st_.min_depth_m - Z(j));
    v.image_px = std::max(v.image_px, st_.min_margin_px - cam.MinMarginPx(img));
    r->poses_Y.push_back(Y);
    r->image_px.push_back(img);
    r->depths.push_back(Z);
    if (p_.robot != nullptr) {
      r->joints.push_back(q);
      v.joint_fraction = std::max(v.joint_fraction, st_.joint_margin - p_.robot->MinJointMargin(q));
      if (k < n_poses && !broken) {
        const Vector6d Ynext = PathAt(x, static_cast<double>(k + 1) / n_poses);
        const Vector6d dY = (k + 1 == n_poses ? Vector6d::Zero().eval() : Ynext) - Y;
        double ratio = 0.0;
        Joints dq;
        if (JointStep(*p_.robot, q, Y, dY, &ratio, &dq, img_.TranslationScale())) {
          q += dq;
        } else {
          broken = true;
        }
        v.jacobian_ratio = std::max(v.jacobian_ratio, st_.min_jacobian_ratio - ratio);
      }
    }
  }
  v.joint_path_broken = broken;
  if (p_.robot == nullptr) v.joint_fraction = v.jacobian_ratio = 0.0;
  v.image_px = std::max(0.0, v.image_px);
  v.depth_m = std::max(0.0, v.depth_m);
  v.joint_fraction = std::max(0.0, v.joint_fraction);
  v.jacobian_ratio = std::max(0.0, v.jacobian_ratio);
  if (!std::isfinite(v.image_px)) v.image_px = std::numeric_limits<double>::max();
  return v;
}

}  // namespace nlopt_traj
}  // namespace vsplan
