#include "planners/classic/predictive.h"

#include <algorithm>
#include <cmath>

#include <nlopt.h>

namespace vsplan {

namespace {

double CostThunk(unsigned, const double* x, double* grad, void* data) {
  return static_cast<PredictiveTracker*>(data)->Cost(x, grad);
}
void ConstraintThunk(unsigned, double* c, unsigned, const double* x, double* grad, void* data) {
  static_cast<PredictiveTracker*>(data)->Constraints(c, x, grad);
}

// The kinematics of one static point seen by a camera moving with twist (v, w), camera frame: normalised
// coordinates (x, y) and depth Z (the interaction matrix of the point and Zdot = -v_z - y Z w_x + x Z w_y).
void PointRate(double x, double y, double Z, const Vector6d& t, double f[3]) {
  const double vx = t(0), vy = t(1), vz = t(2), wx = t(3), wy = t(4), wz = t(5);
  f[0] = -vx / Z + x * vz / Z + x * y * wx - (1.0 + x * x) * wy + y * wz;
  f[1] = -vy / Z + y * vz / Z + (1.0 + y * y) * wx - x * y * wy - x * wz;
  f[2] = -vz - y * Z * wx + x * Z * wy;
}

}  // namespace

bool PredictiveOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (horizon < 1 || horizon > 50) return fail("control.horizon: must be an integer in 1..50");
  if (!(period_s > 0.0) || !std::isfinite(period_s)) return fail("control.period_s: must be > 0");
  if (latency_periods < 0 || latency_periods > 16) return fail("predictive: latency of more than 16 periods");
  if (!(max_linear_mps > 0.0) || !(max_angular_radps > 0.0)) return fail("predictive: velocity bounds must be > 0");
  if (!(effort_weight >= 0.0) || !std::isfinite(effort_weight)) return fail("control.effort_weight: must be >= 0");
  if (!(visibility_margin_px >= 0.0)) return fail("predictive: the visibility margin must be >= 0");
  if (max_evaluations < 1) return fail("predictive: max_evaluations must be >= 1");
  return true;
}

PredictiveTracker::PredictiveTracker(const Camera& camera, const ReferenceTrajectory* reference,
                                     const PredictiveOptions& options)
    : camera_(camera), reference_(reference), options_(options) {
  n_ = reference_->depth.dim();
  const int N = options_.horizon, nv = 6 * N;
  x0_.setZero(3 * n_);
  state_.setZero(3 * n_);
  ref_.setZero(2 * n_, N);
  V_.setZero(nv);
  V_cached_.setZero(nv);
  S_.setZero(3 * n_, nv);
  S_next_.setZero(3 * n_, nv);
  pix_.setZero(2 * n_, N);
  J_.setZero(2 * n_ * N, nv);
  lb_.resize(nv);
  ub_.resize(nv);
  for (int k = 0; k < N; ++k) {
    for (int i = 0; i < 6; ++i) {
      const double b = i < 3 ? options_.max_linear_mps : options_.max_angular_radps;
      lb_(6 * k + i) = -b;
      ub_(6 * k + i) = b;
    }
  }
  tol_.setConstant(n_constraints(), 1e-6);
  nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, static_cast<unsigned>(nv));
  nlopt_set_min_objective(opt, CostThunk, this);
  nlopt_add_inequality_mconstraint(opt, static_cast<unsigned>(n_constraints()), ConstraintThunk, this, tol_.data());
  nlopt_set_lower_bounds(opt, lb_.data());
  nlopt_set_upper_bounds(opt, ub_.data());
  nlopt_set_xtol_rel(opt, 1e-6);
  nlopt_set_ftol_rel(opt, 1e-9);
  nlopt_set_maxeval(opt, options_.max_evaluations);
  opt_ = opt;
}

PredictiveTracker::~PredictiveTracker() { nlopt_destroy(static_cast<nlopt_opt>(opt_)); }

void PredictiveTracker::Step(const Vector6d& v, Eigen::VectorXd* state) const {
  const double T = options_.period_s;
  for (int j = 0; j < n_; ++j) {
    double f[3];
    PointRate((*state)(3 * j), (*state)(3 * j + 1), (*state)(3 * j + 2), v, f);
    for (int r = 0; r < 3; ++r) (*state)(3 * j + r) += T * f[r];
  }
}

void PredictiveTracker::SetProblem(double t_s, const ImageVec& s_now, const PointVec& Z_now, const Vector6d& v_previous) {
  for (int j = 0; j < n_; ++j) {
    const Eigen::Vector2d m = camera_.PixelToNormalised(s_now.segment<2>(2 * j));
    x0_(3 * j) = m.x();
    x0_(3 * j + 1) = m.y();
    x0_(3 * j + 2) = Z_now(j);
  }
  ImageVec s;
  for (int k = 0; k < options_.horizon; ++k) {
    reference_->Evaluate(t_s + (k + 1) * options_.period_s, &s, nullptr, nullptr);
    ref_.col(k) = s;
  }
  v_prev_ = v_previous;
  cache_valid_ = false;
}

void PredictiveTracker::Rollout(const double* V) {
  const int N = options_.horizon, nv = 6 * N;
  if (cache_valid_ && std::equal(V, V + nv, V_cached_.data())) return;
  const double T = options_.period_s;
  state_ = x0_;
  S_.setZero();
  for (int k = 0; k < N; ++k) {
    const Vector6d v = Eigen::Map<const Vector6d>(V + 6 * k);
    for (int j = 0; j < n_; ++j) {
      const double x = state_(3 * j), y = state_(3 * j + 1), Z = state_(3 * j + 2);
      const double vx = v(0), vy = v(1), vz = v(2), wx = v(3), wy = v(4), wz = v(5);
      // A = d f / d (x, y, Z), B = d f / d twist (PointRate).
      Eigen::Matrix3d A;
      A << vz / Z + y * wx - 2.0 * x * wy, x * wx + wz, (vx - x * vz) / (Z * Z),
          -y * wy - wz, vz / Z + 2.0 * y * wx - x * wy, (vy - y * vz) / (Z * Z),
          Z * wy, -Z * wx, -y * wx + x * wy;
      Eigen::Matrix<double, 3, 6> B;
      B << -1.0 / Z, 0.0, x / Z, x * y, -(1.0 + x * x), y,
          0.0, -1.0 / Z, y / Z, 1.0 + y * y, -x * y, -x,
          0.0, 0.0, -1.0, -y * Z, x * Z, 0.0;
      // S_{k+1} = (I + T A) S_k + T B e_k: only the columns of the twists before k are non-zero.
      S_next_.block(3 * j, 0, 3, 6 * k).noalias() =
          (Eigen::Matrix3d::Identity() + T * A) * S_.block(3 * j, 0, 3, 6 * k);
      S_next_.block<3, 6>(3 * j, 6 * k) = T * B;
      double f[3];
      PointRate(x, y, Z, v, f);
      for (int r = 0; r < 3; ++r) state_(3 * j + r) += T * f[r];
    }
    S_.leftCols(6 * (k + 1)) = S_next_.leftCols(6 * (k + 1));
    for (int j = 0; j < n_; ++j) {
      const double x = state_(3 * j), y = state_(3 * j + 1);
      pix_(2 * j, k) = camera_.au * x + camera_.auv * y + camera_.u0;
      pix_(2 * j + 1, k) = camera_.av * y + camera_.v0;
      // d pixel / d state = [[au, auv, 0], [0, av, 0]]
      const int row = 2 * n_ * k + 2 * j;
      J_.block(row, 0, 1, nv) = camera_.au * S_.row(3 * j) + camera_.auv * S_.row(3 * j + 1);
      J_.block(row + 1, 0, 1, nv) = camera_.av * S_.row(3 * j + 1);
    }
  }
  std::copy(V, V + nv, V_cached_.data());
  cache_valid_ = true;
}

double PredictiveTracker::Cost(const double* V, double* grad) {
  Rollout(V);
  const int N = options_.horizon, nv = 6 * N;
  const double mu = options_.effort_weight;
  double J = 0.0;
  if (grad) std::fill(grad, grad + nv, 0.0);
  for (int k = 0; k < N; ++k) {
    for (int r = 0; r < 2 * n_; ++r) {
      const double e = pix_(r, k) - ref_(r, k);
      J += e * e;
      if (grad) {
        const int row = 2 * n_ * k + r;
        for (int c = 0; c < 6 * (k + 1); ++c) grad[c] += 2.0 * e * J_(row, c);
      }
    }
    for (int i = 0; i < 6; ++i) {
      const double before = k == 0 ? v_prev_(i) : V[6 * (k - 1) + i];
      const double d = V[6 * k + i] - before;
      J += mu * d * d;
      if (grad) {
        grad[6 * k + i] += 2.0 * mu * d;
        if (k > 0) grad[6 * (k - 1) + i] -= 2.0 * mu * d;
      }
    }
  }
  ++evaluations_;
  return J;
}

void PredictiveTracker::Constraints(double* c, const double* V, double* grad) {
  Rollout(V);
  const int N = options_.horizon, nv = 6 * N;
  const double m = options_.visibility_margin_px, W = camera_.width_px, H = camera_.height_px;
  int i = 0;
  for (int k = 0; k < N; ++k) {
    for (int j = 0; j < n_; ++j) {
      const double u = pix_(2 * j, k), v = pix_(2 * j + 1, k);
      const int ru = 2 * n_ * k + 2 * j, rv = ru + 1;
      const double vals[4] = {m - u, u - (W - m), m - v, v - (H - m)};
      const int rows[4] = {ru, ru, rv, rv};
      const double sign[4] = {-1.0, 1.0, -1.0, 1.0};
      for (int q = 0; q < 4; ++q, ++i) {
        c[i] = vals[q];
        if (grad) {
          for (int col = 0; col < nv; ++col) grad[static_cast<size_t>(i) * nv + col] = sign[q] * J_(rows[q], col);
        }
      }
    }
  }
}

bool PredictiveTracker::Compute(double t_s, const ImageVec& s_measured, Vector6d* twist) {
  const int d = std::min(options_.latency_periods, history_count_);
  const double T = options_.period_s;
  // The measured image was taken d periods ago: its depths are the reference's then, and the state is rolled
  // forward through the d twists commanded since (oldest first).
  ImageVec s_ref;
  PointVec Z;
  reference_->Evaluate(t_s - d * T, &s_ref, nullptr, &Z);
  Z = (options_.depth_scale * Z.array() + options_.depth_bias_m).matrix();
  const Vector6d v_last = history_count_ > 0 ? history_[(history_count_ - 1) % 16] : Vector6d::Zero();
  SetProblem(t_s, s_measured, Z, v_last);
  for (int i = d; i >= 1; --i) Step(history_[(history_count_ - i) % 16], &x0_);
  // Warm start: the previous solution shifted by one period (its last twist repeated).
  const int N = options_.horizon;
  for (int k = 0; k + 1 < N; ++k) V_.segment<6>(6 * k) = V_.segment<6>(6 * (k + 1));
  V_ = V_.cwiseMax(lb_).cwiseMin(ub_);
  double f = 0.0;
  evaluations_ = 0;
  last_result_ = nlopt_optimize(static_cast<nlopt_opt>(opt_), V_.data(), &f);
  if (!V_.allFinite()) {
    V_.setZero();
    return false;
  }
  *twist = V_.head<6>();
  history_[history_count_ % 16] = *twist;
  ++history_count_;
  return true;
}

}  // namespace vsplan
