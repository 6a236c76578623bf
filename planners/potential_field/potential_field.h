// The potential-field planner of Mezouar & Chaumette (2002), section III: attraction to the goal pose (11),
// repulsion from the image border (13)-(14) and from the joint limits (12), modified forces through the
// pseudo-inverse, the transition (1) and the joint path (10).
#pragma once

#include <memory>
#include <string>

#include "core/joint_path.h"
#include "core/planner.h"
#include "core/scaled_scene.h"

namespace vsplan {

// How the repulsive potentials combine their features (docs/potential_field.md).
enum class Barrier {
  kProduct,   // the paper's (12)/(13): V = -v^2 log prod(...), v one product over all features
  kPerFeature // a sum of one-feature barriers, V = sum_i -(f_i^2 - b_i^2)^2 log(1 - f_i^2) outside the band
};
const char* ToString(Barrier b);
bool FromString(const std::string& name, Barrier* b);

// How a repulsive potential becomes a force in Y (docs/potential_field.md).
enum class Repulsion {
  kPseudoInverse,  // the paper's (12)/(14): F = -(dfeatures/dY)^+ grad V (a Gauss-Newton direction; F is then
                   // not the gradient of any potential, and can drift along a constraint)
  kGradient,       // F = -(dfeatures/dY)^T grad V = -grad_Y V: the total force is minus the gradient of the
                   // single scalar V_Y + gamma V_s + chi V_q
  kGradientVisibility  // the gradient form for the visibility force, the paper's for the joint-limit force
};
const char* ToString(Repulsion r);
bool FromString(const std::string& name, Repulsion* r);

// What the planner does when its path stalls (docs/potential_field.md, "Escapes").
enum class Escape {
  kRaiseGains,       // the paper's: multiply gamma and chi by escape_factor, at most max_escapes times, then
                     // report local_minimum
  kSwitchRepulsion,  // as kRaiseGains; if that still ends in local_minimum under a repulsion other than
                     // gradient, plan again from the start with repulsion: gradient in the time left
  // The three below act when the descent ends in local_minimum, not_converged or planning_failed (a stall, the
  // iteration limit, a singular or blocked step); each draws from a generator seeded by `seed` and the problem
  // (so the same case gives the same plan), and each continues from the stalled path cut at its pose nearest
  // the goal. Their rows' messages name the route that solved the case.
  kRandomWalk,       // Barraquand-Latombe RPP: a walk towards a random point escape_scale * ||Y_stall|| away
                     // (at most n_poses / 2 steps, both repulsions on), then a descent to Y* = 0; a walk whose
                     // descent ends nearer the goal becomes the new stalled path; at most escape_attempts walks
  kVirtualGoal,      // a descent to an intermediate goal W = Y_stall / 2 + r e (e a random unit direction
                     // orthogonal to Y_stall, r = escape_scale * ||Y_stall|| * (1 + attempt / 2)), then to
                     // Y* = 0; each attempt from the same stalled path; at most escape_attempts goals
  kHybridRrtConnect  // ompl_rrtconnect (from the registry) plans from the start; its path, cut into
                     // hybrid_waypoints waypoints, is followed by potential-field descents from one waypoint to
                     // the next (the re-smoothing); when one of them fails, the sampled path itself is returned
};
const char* ToString(Escape e);
bool FromString(const std::string& name, Escape* e);

// What attracts the path to the goal (docs/potential_field.md, "Joint-space attraction").
enum class Attraction {
  kAuto,   // kJoint when the problem has an arm, a known target and chi > 0; else kPose
  kPose,   // the paper's (11): V_Y = 1/2 ||Y||^2 in the camera pose Y (the straight camera path)
  kJoint   // V = 1/2 ||q' - q'*||^2 in the normalised joints (q* an inverse-kinematics solution of the desired
           // pose), the repulsions mapped to the joints through the arm's Jacobian; needs an arm and a known
           // target (else kPose)
};
const char* ToString(Attraction a);
bool FromString(const std::string& name, Attraction* a);

// A named set of values of three options (repulsion, escape, joint_fade_radius), which it fixes over any other
// value of them; the other options apply as given.
enum class Preset {
  kNone,   // the defaults
  kPaper   // the paper's exact form: repulsion pseudo_inverse, escape raise_gains, joint_fade_radius 0,
           // attraction pose
};

struct PotentialFieldOptions {
  Preset preset = Preset::kNone;   // the preset the values were read with (already applied to the fields below)
  double gamma = 1.0;              // weight of the visibility force F_s in (7)
  double chi = 1.0;                // weight of the joint-limit force F_q in (7)
  double alpha_px = 20.0;          // influence distance of the image border, pixels
  double joint_influence = 0.1;    // l_j as a fraction of each joint's range
  int n_poses = 500;               // step length eps = ||Y_i|| / n_poses (the straight path has n_poses + 1 poses)
  Barrier barrier = Barrier::kPerFeature;  // see Barrier
  Repulsion repulsion = Repulsion::kGradient;  // see Repulsion (the paper's: kPseudoInverse)
  int stall_window = 100;          // steps over which progress towards Y* = 0 is measured
  double stall_progress = 0.02;    // a window gaining less than this fraction of (window * eps) is a stall
  double escape_factor = 2.0;      // gamma and chi are multiplied by this at each escape attempt
  int max_escapes = 3;             // stalls allowed before reporting local_minimum
  Escape escape = Escape::kHybridRrtConnect;  // see Escape (the paper's: kRaiseGains)
  int max_steps_factor = 20;       // iteration limit = max_steps_factor * n_poses
  double min_jacobian_ratio = 5e-3;  // |det J| / prod ||J_i|| below this ends the plan: a singular joint path
  int max_step_halvings = 12;      // a step that takes a point out of the image is halved up to this often
  int escape_attempts = 8;         // walks (random_walk) or intermediate goals (virtual_goal) tried
  double escape_scale = 0.5;       // walk length / intermediate-goal offset as a fraction of ||Y_stall||
  int seed = 1;                    // >= 1; with the problem, seeds the escapes' generator (and ompl_rrtconnect's)
  int hybrid_waypoints = 128;      // waypoints of the sampled path re-smoothed by hybrid_rrtconnect
  int hybrid_iterations = 1000000;  // hybrid_rrtconnect's search budget: evaluations of ompl_rrtconnect's
                                   // termination condition (one per RRTConnect iteration): deterministic
  double hybrid_time_cap_s = 20.0;  // s, wall clock: a safety cap on that search only (reported when it fires)
  int hybrid_attempts = 2;         // searches of hybrid_rrtconnect, each with its own seed and hybrid_iterations,
                                   // until one gives a valid path (2: docs/potential_field.md, measured on
                                   // arm_workspace seeds 1 and 2)
  double joint_fade_radius = 2.0;  // Y units; > 0: the joint force is scaled by JointFade (0: off, the paper's)
  Attraction attraction = Attraction::kAuto;  // see Attraction (the paper's: kPose)

  bool IsValid(std::string* error) const;
  // Reads the options by name (the keys are the field names, barrier as "product" / "per_feature", repulsion
  // as "pseudo_inverse" / "gradient" / "gradient_visibility", escape as "raise_gains" / "switch_repulsion" /
  // "random_walk" / "virtual_goal" / "hybrid_rrtconnect").
  // `preset: paper` fixes the paper's three values over any value given for them (options arrive merged from
  // layers: a scenario file's `repulsion: gradient` under a suite's `preset: paper`); every other key applies
  // (e.g. {preset: paper, chi: 0}).
  static bool FromOptions(const Options& o, PotentialFieldOptions* out, std::string* error);
  // The defaults with preset p applied.
  static PotentialFieldOptions WithPreset(Preset p);
  static std::vector<std::string> Keys();
  // The rows every one of the above comes from (core/options.h).
  static const OptionTable<PotentialFieldOptions>& Table();
};

// The joint-band fade (docs/potential_field.md, "Joint band fade"): the joint-limit force is multiplied by
// w(d) = min(1, d / joint_fade_radius), d = ||Y - Y_goal||, so that near the goal the attraction wins over a joint
// that sits in its band (an active joint repulsion moves the minimum of the total potential off Y* = 0). The
// barrier still diverges at the limit and every step is still checked, so the path never leaves a joint range.
// 1 when joint_fade_radius is 0.
double JointFade(const PotentialFieldOptions& options, double distance_to_goal);

// A start with ||Y|| <= kGoalToleranceY (m and rad, or the scaled units of an unknown target) is the goal: a
// success with the single pose Y* = 0.
constexpr double kGoalToleranceY = 1e-9;

class PotentialFieldPlanner final : public Planner {
 public:
  // `registry` (not owned, may be null) provides ompl_rrtconnect to the hybrid_rrtconnect escape.
  PotentialFieldPlanner(std::string name, PotentialFieldOptions options, const Registry* registry = nullptr)
      : name_(std::move(name)), options_(options), registry_(registry) {}
  std::string name() const override { return name_; }
  PlanResult Solve(const PlanningProblem& problem, const Termination& termination) override;

 private:
  std::string name_;
  PotentialFieldOptions options_;
  const Registry* registry_;
};

// The repulsive potential of one feature set in normalised units: features f_i with |f_i| < 1 inside the
// admissible box, band edges b_i (0 < b_i < 1). Returns V and writes dV/df into *grad (same size as f).
// Exposed for the finite-difference tests.
template <typename Vec>
double BarrierPotential(Barrier kind, const Vec& f, const Vec& b, Vec* grad);

// The three forces at one pose (exposed for tests and the microbenchmark). The visibility force is
// -(L' M)^+ grad V_s, the joint force -(dq'/dY)^+ grad V_q, both in Y units (with Repulsion::kGradient the
// transposes instead of the pseudo-inverses); q is used only with a robot.
struct ForceTerms {
  Vector6d attractive = Vector6d::Zero();
  Vector6d visibility = Vector6d::Zero();
  Vector6d joints = Vector6d::Zero();
  ImageVec s_px;   // image at this pose (estimated camera)
  PointVec Z_m;    // depths at this pose
  Matrix6d J_q = Matrix6d::Zero();  // robot Jacobian at q, when the joint force needed it (reused by the joint step)
  bool has_J = false;
  JacobianLu J_lu;        // its LU, when the gradient joint force needed it (reused by the joint step)
  bool has_J_lu = false;
  ThetaUTrig trig{Eigen::Vector3d::Zero()};  // sin and cos of the pose's theta-u, and
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // its rotation: M(Y) of the joint step from this pose
  double V_s = 0.0, V_q = 0.0;
  bool in_front = true;   // every point in front of the camera
  bool inside = true;     // every point strictly inside the image
  bool ok = true;         // the pseudo-inverses were well defined
};
// For an unknown target, `scene` (MakeScaledScene of the problem) predicts the image by (22)-(24) and Y is the
// scaled state [t / d* ; theta-u]; the depths reported are rho * dhat*. For a known target scene is null.
void ComputeForces(const PlanningProblem& problem, const PotentialFieldOptions& opt, const Vector6d& Y,
                   const Joints& q, bool want_visibility, bool want_joints, ForceTerms* out,
                   const ScaledScene* scene = nullptr);
// The scaled scene of an unknown-target problem; false with *error when the problem does not define one.
bool MakeProblemScene(const PlanningProblem& problem, ScaledScene* scene, std::string* error);

// Joint step of eq. (10): dq = J^{-1}(q) M(Y) dY by LU; false when J is near-singular (Hadamard ratio
// |det J| / prod ||J_i|| below min_ratio).
bool JointStep(const Matrix6d& J, const Vector6d& Y, const Vector6d& dY, double min_ratio, Joints* dq,
               double translation_scale = 1.0);

// Joint-space attraction (docs/potential_field.md, "Joint-space attraction"). The state is x = q' (the normalised
// joints, RobotModel::Normalise), attracted to x* = q'*; the forces are minus the gradients in x of
// V_x = 1/2 ||x - x*||^2, V_s (the image barrier, mapped through ds/dx = L' J D^{-1}) and V_q (the joint barrier,
// directly in x), so that F = F_x + gamma F_s + chi F_q is minus the gradient of one scalar potential.
struct JointForceTerms {
  Pose camera_in_desired;  // the camera pose in F* at q: Y = PoseToY(camera_in_desired)
  ImageVec s_px;           // image (estimated camera)
  PointVec Z_m;            // depths
  Matrix6d J = Matrix6d::Zero();  // CameraJacobian(q)
  JacobianLu J_lu;                // its factor: the singularity test (Hadamard ratio) and det J's sign
  Vector6d attractive = Vector6d::Zero();  // -(x - x*)
  Vector6d visibility = Vector6d::Zero();  // -grad_x V_s = -D^{-1} J^T L'^T grad_f V_s
  Vector6d joints = Vector6d::Zero();      // -grad_x V_q
  double V_s = 0.0, V_q = 0.0;
  bool in_front = true;       // every point in front of the camera
  bool inside = true;         // every point strictly inside the image
  bool within_limits = true;  // every |q'| < 1
};
// The forces at q for the known-target problem with an arm; desired_T_base = problem.base_T_desired^{-1}.
// alpha_px and joint_influence are the options' (the planner narrows them to the goal's margins first).
void ComputeJointForces(const PlanningProblem& problem, const PotentialFieldOptions& opt, const Pose& desired_T_base,
                        const Joints& q, const Joints& x_goal, bool want_visibility, bool want_joints,
                        JointForceTerms* out);
// True when the planner with these options descends in the joints (attraction joint, or auto with chi > 0):
// the problem has an arm and a known target.
bool UsesJointAttraction(const PotentialFieldOptions& options, const PlanningProblem& problem);
// The goal configuration q* of the joint-space attraction: the first inverse-kinematics solution of the desired
// pose (seeds q_initial, the middle of the ranges, then 48 from a fixed generator, as ompl_rrtconnect) inside
// the limits, regular (Hadamard ratio >= min_jacobian_ratio) and on the start's side of every singularity (det J
// of the same sign); each revolute joint then taken at the turn (q +- 2 pi k inside its range) nearest q_initial.
// False with *why when there is none.
bool JointGoal(const PlanningProblem& problem, const PotentialFieldOptions& options, Joints* q_goal, std::string* why);

void RegisterPotentialField(Registry* registry);

}  // namespace vsplan
