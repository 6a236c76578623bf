// Visual predictive tracking of the planned reference (issue 15, part 3; in the spirit of Allibert, Courtial
// and Chaumette, "Predictive control for constrained image-based visual servoing", IEEE T-RO 2010).
//
// At each control period t the tracker chooses the next N camera twists v_0..v_{N-1} (constant over one period
// T each) that minimise
//   J = sum_{k=1..N} ||s_k - s*(t + k T)||^2 + mu sum_{k=0..N-1} ||v_k - v_{k-1}||^2      (px^2)
// where s_k is the image predicted by the estimated model (estimated intrinsics; each point's normalised
// coordinates and depth integrated by Euler steps of the point kinematics under the twist, the depth starting
// from the reference's Z*(t)), v_{-1} the twist applied last period; subject to box bounds on every twist
// component and to every predicted point staying inside the estimated camera's image (4 n N inequalities).
// Solved by NLopt's SLSQP with the analytic gradients below, warm-started from the previous solution shifted
// by one period; v_0 is applied. With a known latency of d periods the measured image (taken d periods ago) is
// first rolled forward through the d twists commanded since (a Smith predictor on the same model).
//
// Heap: every buffer is sized once in the constructor; Rollout, Cost and Constraints allocate nothing.
// nlopt_optimize itself allocates SLSQP's work arrays on every call (NLopt gives no way to keep them).
#pragma once

#include <memory>
#include <string>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/control.h"
#include "core/tracker.h"

namespace vsplan {

struct PredictiveOptions {
  int horizon = 5;                 // N, twists optimised per period
  double period_s = 0.04;          // T, the control period (the model's step)
  int latency_periods = 0;         // d, the known latency of the measured image, periods
  double max_linear_mps = 0.5;     // bound of each linear twist component, m/s
  double max_angular_radps = 2.0;  // bound of each angular twist component, rad/s
  double effort_weight = 1.0;      // mu, px^2 per (m/s)^2 or (rad/s)^2 of twist change
  double visibility_margin_px = 0.0;  // predicted points kept at least this far inside the image, px
  int max_evaluations = 60;        // SLSQP evaluations per period
  double depth_scale = 1.0;        // depths used by the model: depth_scale * Z*(t) + depth_bias_m (disturbances)
  double depth_bias_m = 0.0;
  bool IsValid(std::string* error) const;
};

class PredictiveTracker final : public ReferenceTracker {
 public:
  // The reference must outlive the tracker; n_points = reference.depth.dim().
  PredictiveTracker(const Camera& camera, const ReferenceTrajectory* reference, const PredictiveOptions& options);
  ~PredictiveTracker() override;
  PredictiveTracker(const PredictiveTracker&) = delete;
  PredictiveTracker& operator=(const PredictiveTracker&) = delete;

  bool Compute(double t_s, const ImageVec& s_measured, Vector6d* twist) override;

  // The problem of one period, exposed for the gradient tests: SetProblem fixes the start state (from a
  // measured image and depths at t) and the reference samples; Cost and Constraints are what SLSQP sees
  // (grad may be null; constraints: 4 n N values, c <= 0 feasible, grad row-major m x 6N).
  void SetProblem(double t_s, const ImageVec& s_now, const PointVec& Z_now, const Vector6d& v_previous);
  double Cost(const double* V, double* grad);
  void Constraints(double* c, const double* V, double* grad);
  int n_variables() const { return 6 * options_.horizon; }
  int n_constraints() const { return 4 * n_ * options_.horizon; }
  // Last solve: NLopt's result code and the evaluations it used.
  int last_result() const { return last_result_; }
  int last_evaluations() const { return evaluations_; }

 private:
  // Predicted pixels pix_ (2n x N) and their Jacobian J_ (2n N x 6N) for the twists V, cached on V.
  void Rollout(const double* V);
  // One Euler step of the point states x_ (3n) under v, without sensitivities.
  void Step(const Vector6d& v, Eigen::VectorXd* state) const;

  Camera camera_;
  const ReferenceTrajectory* reference_;
  PredictiveOptions options_;
  int n_ = 0;
  Eigen::VectorXd x0_;        // 3n start state: x, y (normalised), Z per point
  Eigen::MatrixXd ref_;       // 2n x N reference pixels s*(t + k T)
  Vector6d v_prev_ = Vector6d::Zero();
  Eigen::VectorXd V_;         // 6N current solution (warm start)
  Eigen::VectorXd V_cached_;  // the V of pix_ / J_
  bool cache_valid_ = false;
  Eigen::VectorXd state_;     // 3n work state
  Eigen::MatrixXd S_;         // 3n x 6N sensitivities of the state
  Eigen::MatrixXd S_next_;
  Eigen::MatrixXd pix_;       // 2n x N
  Eigen::MatrixXd J_;         // 2n N x 6N
  Eigen::VectorXd lb_, ub_, tol_;
  Vector6d history_[16];      // twists commanded in the last periods (ring), for the latency roll-forward
  int history_count_ = 0;
  void* opt_ = nullptr;       // nlopt_opt
  int last_result_ = 0;
  int evaluations_ = 0;
};

}  // namespace vsplan
