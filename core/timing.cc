#include "core/timing.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/geometry.h"

namespace vsplan {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// The largest squared path speed a stage may get when nothing bounds it (a stage where every planned quantity
// is momentarily at rest and no acceleration limit applies): pdot <= 1e6, i.e. no time on that stage.
constexpr double kMaxX = 1e12;

// dq/dp and d2q/dp2 of component j at knot k (exact, from the segment cubics).
void KnotDerivatives(const NaturalCubicSpline& sp, int k, int j, double* d1, double* d2) {
  double c[4];
  const int last = sp.n_samples() - 1;
  if (k < last) {
    sp.SegmentCoefficients(k, j, c);
    *d1 = c[1];
    *d2 = 2.0 * c[2];
  } else {
    const double h = sp.dt();
    sp.SegmentCoefficients(last - 1, j, c);
    *d1 = c[1] + (2.0 * c[2] + 3.0 * c[3] * h) * h;
    *d2 = 2.0 * c[2] + 6.0 * c[3] * h;
  }
}

// Velocity limit ||v|| <= V with v = q' pdot: ||q'||^2 x - V^2 <= 0.
void AddSpeed(double sq_norm, double V, std::vector<StageConstraint>* out) {
  if (V > 0.0) out->push_back({0.0, sq_norm, -V * V});
}
// Acceleration limit |q' u + q'' x| <= A, both signs.
void AddAcceleration(double d1, double d2, double A, std::vector<StageConstraint>* out) {
  if (A > 0.0) {
    out->push_back({d1, d2, -A});
    out->push_back({-d1, -d2, -A});
  }
}

bool FitRows(double dt, const std::vector<Eigen::VectorXd>& rows, NaturalCubicSpline* sp, std::string* error) {
  Eigen::MatrixXd M(static_cast<Eigen::Index>(rows.size()), rows[0].size());
  for (size_t k = 0; k < rows.size(); ++k) M.row(static_cast<Eigen::Index>(k)) = rows[k].transpose();
  return sp->Fit(dt, M, error);
}

// Angular velocity of the camera per unit of p (camera frame): w = Jr(theta-u) d(theta-u)/dp.
// Evaluate holds the curve constant outside (0, duration) (zero derivative at the very ends): p is taken
// 1e-9 of a knot spacing inside.
Eigen::Vector3d AngularRate(const NaturalCubicSpline& Y, double p) {
  const double eps = 1e-9 * Y.dt();
  double v[6], d[6];
  Y.Evaluate(std::min(Y.duration() - eps, std::max(eps, p)), v, d);
  const Eigen::Vector3d tu(v[3], v[4], v[5]), dtu(d[3], d[4], d[5]);
  return RightJacobianSO3(tu) * dtu;
}

// The feasible interval of x for the constraints a u + b x + c <= 0 (u free), by Fourier-Motzkin elimination of
// u: every lower bound on u must lie below every upper bound. [lo, hi] within [0, kMaxX]; lo > hi if empty.
void FeasibleX(const StageConstraint* cs, int n, double* lo, double* hi) {
  *lo = 0.0;
  *hi = kMaxX;
  auto bound = [&](double coef, double rhs) {  // coef x <= rhs
    if (coef > 0.0) {
      *hi = std::min(*hi, rhs / coef);
    } else if (coef < 0.0) {
      *lo = std::max(*lo, rhs / coef);
    } else if (rhs < 0.0) {
      *lo = kInf;  // 0 <= rhs < 0: infeasible
    }
  };
  for (int i = 0; i < n; ++i) {
    if (cs[i].a == 0.0) bound(cs[i].b, -cs[i].c);
  }
  for (int l = 0; l < n; ++l) {
    if (!(cs[l].a < 0.0)) continue;  // u >= (-b x - c) / a
    for (int p = 0; p < n; ++p) {
      if (!(cs[p].a > 0.0)) continue;  // u <= (-b x - c) / a
      // (-b_l x - c_l) / a_l <= (-b_p x - c_p) / a_p, with a_l < 0 < a_p
      const double al = -cs[l].b / cs[l].a, bl = -cs[l].c / cs[l].a;
      const double ap = -cs[p].b / cs[p].a, bp = -cs[p].c / cs[p].a;
      bound(al - ap, bp - bl);
    }
  }
}

// The constraints of stage k on (u_k, x_k): its own, those of stage k+1 at x_{k+1} = x_k + 2 d u_k (so that
// the limits hold at both ends of the stage's constant u), and lo <= x_{k+1} <= hi.
void StageSystem(const TimingPath& path, int k, double lo_next, double hi_next, std::vector<StageConstraint>* sys) {
  sys->clear();
  const double d = path.p[k + 1] - path.p[k];
  for (const auto& c : path.stages[k]) sys->push_back(c);
  for (const auto& c : path.stages[k + 1]) sys->push_back({c.a + 2.0 * d * c.b, c.b, c.c});
  sys->push_back({-2.0 * d, -1.0, lo_next});
  sys->push_back({2.0 * d, 1.0, -hi_next});
}

}  // namespace

bool TimingLimits::IsValid(std::string* error) const {
  const std::pair<const char*, double> all[] = {
      {"timing.max_linear_mps", max_linear_mps},           {"timing.max_angular_radps", max_angular_radps},
      {"timing.max_linear_mps2", max_linear_mps2},         {"timing.max_angular_radps2", max_angular_radps2},
      {"timing.max_joint_velocity", max_joint_velocity},   {"timing.max_joint_acceleration", max_joint_acceleration},
      {"timing.max_image_speed_pxps", max_image_speed_pxps}};
  for (const auto& kv : all) {
    if (!std::isfinite(kv.second) || kv.second < 0.0) {
      if (error) *error = std::string(kv.first) + ": must be finite and >= 0 (0: no limit)";
      return false;
    }
  }
  if (!(max_linear_mps > 0.0 || max_angular_radps > 0.0 || max_joint_velocity > 0.0 || max_image_speed_pxps > 0.0)) {
    if (error) {
      *error = "timing: topp needs at least one velocity limit > 0 (max_linear_mps, max_angular_radps, "
               "max_joint_velocity or max_image_speed_pxps)";
    }
    return false;
  }
  return true;
}

bool TimingLimits::Any() const {
  return max_linear_mps > 0.0 || max_angular_radps > 0.0 || max_linear_mps2 > 0.0 || max_angular_radps2 > 0.0 ||
         max_joint_velocity > 0.0 || max_joint_acceleration > 0.0 || max_image_speed_pxps > 0.0;
}

bool BuildTimingPath(const PlanResult& plan, double period_s, double translation_scale, const TimingLimits& lim,
                     TimingPath* path, std::string* note, std::string* error) {
  const int N = static_cast<int>(plan.image_px.size());
  if (N < 2) {
    if (error) *error = "timing: topp needs a plan of at least 2 poses, got " + std::to_string(N);
    return false;
  }
  if (note) note->clear();
  path->p.resize(N);
  path->stages.assign(N, {});
  for (int k = 0; k < N; ++k) path->p[k] = k * period_s;

  NaturalCubicSpline image;
  {
    std::vector<Eigen::VectorXd> rows(plan.image_px.begin(), plan.image_px.end());
    if (!FitRows(period_s, rows, &image, error)) return false;
  }
  const bool camera_limits =
      lim.max_linear_mps > 0.0 || lim.max_angular_radps > 0.0 || lim.max_linear_mps2 > 0.0 || lim.max_angular_radps2 > 0.0;
  const bool has_poses = static_cast<int>(plan.poses_Y.size()) == N;
  NaturalCubicSpline Y;
  if (has_poses) {
    std::vector<Eigen::VectorXd> rows(plan.poses_Y.begin(), plan.poses_Y.end());
    if (!FitRows(period_s, rows, &Y, error)) return false;
  } else if (camera_limits && note) {
    *note += "the plan has no camera poses: the camera limits are not applied; ";
  }
  const bool joint_limits = lim.max_joint_velocity > 0.0 || lim.max_joint_acceleration > 0.0;
  const bool has_joints = static_cast<int>(plan.joints.size()) == N;
  NaturalCubicSpline Q;
  if (has_joints) {
    std::vector<Eigen::VectorXd> rows(plan.joints.begin(), plan.joints.end());
    if (!FitRows(period_s, rows, &Q, error)) return false;
  } else if (joint_limits && note) {
    *note += "the plan has no joints: the joint limits are not applied; ";
  }
  const double acc_axis = 1.0 / std::sqrt(3.0);  // per-axis share of a norm limit on a 3-vector
  const double h = 1e-5 * period_s;               // step of the central difference of the angular rate
  const double duration = image.duration();
  for (int k = 0; k < N; ++k) {
    std::vector<StageConstraint>& out = path->stages[k];
    const double pk = path->p[k];
    if (lim.max_image_speed_pxps > 0.0) {
      for (int j = 0; j + 1 < image.dim(); j += 2) {
        double du, dv, d2;
        KnotDerivatives(image, k, j, &du, &d2);
        KnotDerivatives(image, k, j + 1, &dv, &d2);
        AddSpeed(du * du + dv * dv, lim.max_image_speed_pxps, &out);
      }
    }
    if (has_poses && camera_limits) {
      double d1[3], d2[3];
      for (int i = 0; i < 3; ++i) {
        KnotDerivatives(Y, k, i, &d1[i], &d2[i]);
        d1[i] *= translation_scale;
        d2[i] *= translation_scale;
      }
      AddSpeed(d1[0] * d1[0] + d1[1] * d1[1] + d1[2] * d1[2], lim.max_linear_mps, &out);
      for (int i = 0; i < 3; ++i) AddAcceleration(d1[i], d2[i], acc_axis * lim.max_linear_mps2, &out);
      const Eigen::Vector3d w = AngularRate(Y, pk);
      AddSpeed(w.squaredNorm(), lim.max_angular_radps, &out);
      if (lim.max_angular_radps2 > 0.0) {
        // dw/dp by a central difference (one-sided at the ends): w is C1 in p (Jr smooth, theta-u' C1).
        const double a = std::max(1e-9 * period_s, pk - h), b = std::min(duration - 1e-9 * period_s, pk + h);
        const Eigen::Vector3d dw = (AngularRate(Y, b) - AngularRate(Y, a)) / (b - a);
        for (int i = 0; i < 3; ++i) AddAcceleration(w(i), dw(i), acc_axis * lim.max_angular_radps2, &out);
      }
    }
    if (has_joints && joint_limits) {
      for (int i = 0; i < 6; ++i) {
        double d1, d2;
        KnotDerivatives(Q, k, i, &d1, &d2);
        AddSpeed(d1 * d1, lim.max_joint_velocity, &out);
        AddAcceleration(d1, d2, lim.max_joint_acceleration, &out);
      }
    }
  }
  return true;
}

bool TimeLaw::Set(const std::vector<double>& p, const std::vector<double>& x, std::string* error) {
  const size_t K = p.size();
  if (K < 2 || x.size() != K) {
    if (error) *error = "timing: a time law needs at least 2 stages";
    return false;
  }
  p_ = p;
  x_ = x;
  u_.assign(K, 0.0);
  t_.assign(K, 0.0);
  for (size_t k = 0; k + 1 < K; ++k) {
    const double d = p[k + 1] - p[k];
    const double v = std::sqrt(std::max(0.0, x[k])) + std::sqrt(std::max(0.0, x[k + 1]));
    if (!(v > 0.0) || !(d > 0.0)) {
      if (error) *error = "timing: stage " + std::to_string(k) + " would take forever (zero speed at both ends)";
      t_.clear();
      return false;
    }
    u_[k] = (x[k + 1] - x[k]) / (2.0 * d);
    t_[k + 1] = t_[k] + 2.0 * d / v;
  }
  u_[K - 1] = 0.0;
  return true;
}

void TimeLaw::Map(double t_s, double* p, double* pdot) const {
  if (!(t_s > 0.0)) {
    *p = p_.front();
    *pdot = std::sqrt(std::max(0.0, x_.front()));
    return;
  }
  if (t_s >= t_.back()) {
    *p = p_.back();
    *pdot = 0.0;
    return;
  }
  const size_t k = static_cast<size_t>(std::upper_bound(t_.begin(), t_.end(), t_s) - t_.begin()) - 1;
  const double tau = t_s - t_[k];
  const double v0 = std::sqrt(std::max(0.0, x_[k]));
  *pdot = std::max(0.0, v0 + u_[k] * tau);
  *p = std::min(p_[k + 1], p_[k] + (v0 + 0.5 * u_[k] * tau) * tau);
}

bool ToppRa(const TimingPath& path, TimeLaw* law, std::string* error) {
  const int K = static_cast<int>(path.p.size());
  if (K < 2 || static_cast<int>(path.stages.size()) != K) {
    if (error) *error = "timing: topp needs at least 2 stages";
    return false;
  }
  // Backward pass: K_{K-1} = {0} (at rest at the end), K_k = {x_k : some u_k keeps stage k's limits and
  // reaches K_{k+1}} (eq. (9)-(10) of Pham and Pham: the one-step controllable set, an interval).
  std::vector<double> lo(K), hi(K);
  std::vector<StageConstraint> sys;
  {
    double l, u;
    FeasibleX(path.stages[K - 1].data(), static_cast<int>(path.stages[K - 1].size()), &l, &u);
    lo[K - 1] = 0.0;
    hi[K - 1] = 0.0;
    if (l > 0.0) {
      if (error) *error = "timing: the limits forbid stopping at the end of the path";
      return false;
    }
  }
  for (int k = K - 2; k >= 0; --k) {
    StageSystem(path, k, lo[k + 1], hi[k + 1], &sys);
    FeasibleX(sys.data(), static_cast<int>(sys.size()), &lo[k], &hi[k]);
    if (!(lo[k] <= hi[k])) {
      if (error) *error = "timing: no speed at stage " + std::to_string(k) + " reaches the end within the limits";
      return false;
    }
    // The last stage goes from x_{K-2} to x_{K-1} = 0: at x_{K-2} = 0 too it would take forever (the greedy
    // forward pass can land there when the largest speed of stage K-3 only reaches 0). Half the largest
    // speed^2 or more: the last stage then takes at most sqrt(2) times its optimum.
    if (k == K - 2) lo[k] = std::max(lo[k], 0.5 * hi[k]);
  }
  if (lo[0] > 0.0) {
    if (error) *error = "timing: the limits forbid starting at rest";
    return false;
  }
  // Forward pass: from x_0 = 0, the largest u_k that keeps the limits of stage k and lands in K_{k+1}.
  std::vector<double> x(K, 0.0);
  for (int k = 0; k + 1 < K; ++k) {
    StageSystem(path, k, lo[k + 1], hi[k + 1], &sys);
    double umin = -kInf, umax = kInf;
    for (const auto& c : sys) {
      const double r = -(c.b * x[k] + c.c);  // a u <= r
      if (c.a > 0.0) umax = std::min(umax, r / c.a);
      else if (c.a < 0.0) umin = std::max(umin, r / c.a);
    }
    // x_k in K_k guarantees umin <= umax up to rounding; keep the next speed inside K_{k+1}.
    const double u = std::isfinite(umax) ? umax : umin;
    const double d = path.p[k + 1] - path.p[k];
    x[k + 1] = std::min(hi[k + 1], std::max(lo[k + 1], x[k] + 2.0 * d * u));
  }
  x[K - 1] = 0.0;
  return law->Set(path.p, x, error);
}

double UniformSlowdown(const TimingPath& path) {
  double f2 = 0.0;
  for (const auto& st : path.stages) {
    for (const auto& c : st) {
      if (c.b > 0.0 && c.c < 0.0) f2 = std::max(f2, c.b / -c.c);  // b / f^2 <= -c at pdot = 1/f, pddot = 0
    }
  }
  return std::sqrt(f2);
}

double MaxRelativeViolation(const TimingPath& path, const TimeLaw& law) {
  double worst = -kInf;
  const auto& x = law.x();
  const auto& u = law.u();
  const int K = static_cast<int>(path.p.size());
  auto check = [&](const std::vector<StageConstraint>& cs, double uu, double xx) {
    for (const auto& c : cs) worst = std::max(worst, (c.a * uu + c.b * xx + c.c) / std::max(std::abs(c.c), 1e-300));
  };
  for (int k = 0; k + 1 < K; ++k) {
    check(path.stages[k], u[k], x[k]);          // stage k's limits at its start
    check(path.stages[k + 1], u[k], x[k + 1]);  // and at its end, with the same u
  }
  return worst;
}

bool TimeOptimalLaw(const PlanResult& plan, double period_s, double translation_scale, const TimingLimits& limits,
                    TimeLaw* law, std::string* note, std::string* error) {
  TimingPath path;
  return BuildTimingPath(plan, period_s, translation_scale, limits, &path, note, error) && ToppRa(path, law, error);
}

bool UniformPeriodForLimits(const PlanResult& plan, double period_s, double translation_scale,
                            const TimingLimits& limits, double* period_out, std::string* note, std::string* error) {
  TimingPath path;
  if (!BuildTimingPath(plan, period_s, translation_scale, limits, &path, note, error)) return false;
  const double f = UniformSlowdown(path);
  *period_out = f > 0.0 ? f * period_s : period_s;
  return true;
}

}  // namespace vsplan
