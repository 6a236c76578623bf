// The trajectory model behind the NLopt planners (docs in planners/nlopt/nlopt_planners.h): a B-spline
// correction to the straight path in Y, its cost, its sampled constraints and the dense re-check of a path.
// No NLopt header here: this is plain Eigen, shared by the planners and the tests.
#pragma once

#include "core/metrics.h"

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/planner.h"
#include "planners/common/image_model.h"

namespace vsplan {
namespace nlopt_traj {

// Clamped uniform cubic B-spline basis on [0, 1] with n_basis >= 4 functions: knots 0,0,0,0, 1/(n-3), ...,
// (n-4)/(n-3), 1,1,1,1. Writes N_i(s) into B[0..n-1] and dN_i/ds into dB[0..n-1] (dB may be null).
// s is clamped to [0, 1]; at s = 1 the last span is used, so N_{n-1}(1) = 1 and every other N_i(1) = 0
// (and N_0(0) = 1, every other N_i(0) = 0), exactly.
void CubicBSplineBasis(int n_basis, double s, double* B, double* dB);

enum class PathCost { kLength, kEnergy };
const char* ToString(PathCost c);
bool FromString(const std::string& name, PathCost* c);

// What the model needs besides the problem. The margins are the effective ones (already lowered when an end
// of the path sits closer to a limit than the option asks, see NloptPlanner).
struct ModelSettings {
  int n_ctrl = 4;                 // free control points per dimension of Y (K): 6 K variables
  int n_samples = 60;             // m: constraint samples s_j = j / m, j = 1..m
  int min_fine_steps = 240;       // the fine sampling has r m steps, r = ceil(min_fine_steps / m) (+1 if r m is odd)
  PathCost cost = PathCost::kLength;
  double min_margin_px = 20.0;         // every point at least min_margin_px inside the image
  double joint_margin = 0.02;     // every joint at least this fraction of its range inside its limits
  double min_jacobian_ratio = 5e-3;  // |det J| / prod ||J_i|| below this: near-singular arm (as the potential field)
  double min_depth_m = 1e-3;      // every point at Z > min_depth_m
  // false: one constraint per image coordinate, per point depth and per joint (smooth, for the gradient-based
  // algorithms); true: per sample, the maximum over the image coordinates, over the depths and over the joints
  // (4 constraints a sample with an arm, 2 without: COBYLA's cost per iteration grows with their number).
  bool aggregate_per_sample = false;
};

// Dense re-check of a path (every pose of the output), in natural units. Each is the largest amount by which
// a constraint is broken (0 when none is).
struct Violation {
  double image_px = 0.0;       // min_margin_px - margin (px)
  double depth_m = 0.0;        // min_depth_m - Z (m)
  double joint_fraction = 0.0; // joint_margin - MinJointMargin (fraction of range)
  double jacobian_ratio = 0.0; // min_jacobian_ratio - |det J| / prod ||J_i||
  bool joint_path_broken = false;  // the joint step (10) was not finite (singular J): q held from there on
  bool has_robot = false;          // ToString mentions the joint terms only with an arm
  bool truncated = false;          // Output stopped at the Termination: only the poses before it were checked
  // The dense check allows the one plan-check tolerance of core/metrics.h below min_margin_px and the joint margin
  // (kPlanMarginTolerancePx, kPlanJointMarginTolerance): rounding in the dense output never fails a plan.
  bool Ok() const {
    return image_px <= kPlanMarginTolerancePx && depth_m <= 0.0 && joint_fraction <= kPlanJointMarginTolerance &&
           jacobian_ratio <= 0.0 && !joint_path_broken && !truncated;
  }
  // The same in the units of the optimisation's constraints (px, mm, percent of range, percent).
  double MaxScaled() const;
  std::string ToString() const;
};

// Y(s) = (1 - s) Y_i + c(s), c(s) = sum_{j=1..K} P_j N_j(s) with the K + 2 basis functions of
// CubicBSplineBasis(K + 2, .) and P_0 = P_{K+1} = 0, so c(0) = c(1) = 0. Variables x[d K + (j - 1)] = P_j(d),
// d = 0..5 the component of Y (m for d < 3, rad for d >= 3).
//
// Constraints g(x) <= 0 (the layout below; with aggregate_per_sample each group is reduced to its maximum),
// per sample j = 1..m, each the maximum over the fine poses k in (r (j-1), r j]
// (the fine poses between samples are covered, the fixed start k = 0 is not):
//   image, per point and coordinate (2n):  ((u - W/2)^2 - (W/2 - a)^2) / (2 (W/2 - a))  [~ px near the
//     border: a - (distance to the nearer border)], the same for v with H; the fixed goal image at
//     s = 1 is left out;
//   depth, per point (n):                 1000 (min_depth - Z)   [mm];
//   with a robot, per joint (6):          100 (q'^2 - b^2) / (4 b), b = 1 - 2 joint_margin  [~ percent of range:
//     100 (joint_margin - margin)], q' normalised, q by (10) on the fine sampling from q_initial;
//   with a robot (1):                     100 (min_jacobian_ratio - ratio(J(q))) over the J used by the steps.
// Every constraint is tightened by `pad` (same units) in Evaluate.
class TrajectoryModel {
 public:
  // The model's ImageModel gives the start Y_i, the images and depths, and the translation scale of M in (10):
  // Y is [t ; theta-u] (known target) or [t / d* ; theta-u] (unknown target, images by (22)-(24)). The problem
  // must outlive the model; image_ok() is false (with image_error()) when the unknown-target scene is undefined.
  TrajectoryModel(const PlanningProblem& problem, const ModelSettings& settings);
  bool image_ok() const { return image_ok_; }
  const std::string& image_error() const { return image_error_; }
  const ImageModel& image() const { return img_; }

  int n_vars() const { return 6 * K_; }
  int n_constraints() const { return m_ * per_sample_; }
  int n_fine_steps() const { return N_; }
  int per_sample() const { return per_sample_; }
  const Vector6d& Y_initial() const { return Yi_; }

  // Cost() and, if g is not null, the n_constraints() values tightened by pad.
  void Evaluate(const double* x, double pad, double* cost, double* g) const;

  // The cost, Simpson on the fine sampling: energy E = integral of ||dY/ds||^2 ds; length
  // L + Var / (2 ||Y_i||), L = integral of ||dY/ds|| ds and Var = integral of (||dY/ds|| - L)^2 ds = E - L^2, the
  // speed variance, which is 0 at constant speed: L alone is flat along reparametrisations of a curve, Var picks
  // the uniform one (the poses are equally spaced in s). Also writes L and E when asked.
  double Cost(const double* x, double* length = nullptr, double* energy = nullptr) const;

  // Y(s) for coefficients x.
  Vector6d PathAt(const double* x, double s) const;

  // The output: the path at n_poses + 1 poses equally spaced in s (the last exactly Y = 0), with images,
  // depths and joints by (10), and the dense re-check of every constraint at every pose. With a termination,
  // it is polled every 64 poses; once it fires the output stops there (truncated, the poses so far kept).
  Violation Output(const double* x, int n_poses, PlanResult* result, const Termination* termination = nullptr) const;

 private:
  const PlanningProblem& p_;
  ImageModel img_;
  bool image_ok_ = false;
  std::string image_error_;
  ModelSettings st_;
  int K_, m_, r_, N_, n_, per_sample_;
  Vector6d Yi_;
  Eigen::MatrixXd B_, dB_;  // K x (N + 1): free basis functions and their derivatives on the fine sampling
  std::vector<double> simpson_w_;
  std::vector<int> img_index_, depth_index_, joint_index_;  // offset in a sample's block of constraints
  int ratio_index_ = 0;
};

// Hadamard's ratio |det J| / prod_i ||J_i|| (1 for orthogonal columns, 0 at a singularity) and the joint step of
// eq. (10), dq = J^{-1}(q) M(Y, translation_scale) dY by LU (translation_scale: 1 for a known target, dhat* for
// the scaled Y of an unknown one). Returns false when dq is not finite.
bool JointStep(const RobotModel& robot, const Joints& q, const Vector6d& Y, const Vector6d& dY, double* ratio,
               Joints* dq, double translation_scale = 1.0);

}  // namespace nlopt_traj
}  // namespace vsplan
