// NLopt trajectory optimisation behind the common interface (issue 4): nlopt_slsqp (LD_SLSQP) and nlopt_cobyla
// (LN_COBYLA). AUGLAG + LD_LBFGS was tried and is not registered: on known_planar and joint_limits it found the
// same paths as SLSQP 5-10 times slower, and on joint_limits it ran into time_s (or ended in an LBFGS failure
// after ~3.5 s), so its result would depend on the machine's speed.
// NLopt headers stay inside planners/nlopt/*.cc.
//
// Decision variables. The camera path in Y = [t ; theta-u] (camera in F*, docs/conventions.md) is the straight
// path plus a correction that vanishes at both ends:
//     Y(s) = (1 - s) Y_i + c(s),   s in [0, 1],   c(s) = sum_{j=1..K} P_j N_j(s),
// N_0 .. N_{K+1} the clamped uniform cubic B-spline basis (planners/nlopt/trajectory_model.h), P_0 = P_{K+1} = 0,
// so Y(0) = Y_i and Y(1) = 0 exactly (the basis is exactly 0/1 at the ends), and Y is C2. K = n_ctrl control
// points per component of Y: 6 K variables, in m (translation) and rad (theta-u), all 0 at the start (the
// straight path), each bounded by |P| <= ||Y_i|| + 1.
//
// Unknown target (section IV): the same model in the scaled Y = [t / d* ; theta-u] (eq. 20), Y_i =
// PoseToY(initial_scaled), images and depths (Z = rho dhat*) predicted by (22)-(24), and M(Y, dhat*) in the joint
// step (10) (planners/common/image_model.h, shared with the OMPL planners).
//
// Cost (`cost`): `length` = integral of ||dY/ds|| ds (mixed m/rad norm), `energy` = integral of ||dY/ds||^2 ds,
// Simpson on the fine sampling (r m steps, r = ceil(240 / m) made even). Length is flat along reparametrisations
// of the same curve; energy is a strictly convex quadratic (||Y_i||^2 + integral ||c'||^2).
//
// Constraints (vector-valued, add_inequality_mconstraint), per sample s_j = j/m, j = 1..m, each the maximum over
// the fine poses of (s_{j-1}, s_j]: every point at least min_margin_px inside the image (one smooth constraint per
// image coordinate, ~px), in front (Z > 1e-3 m, mm), and with an arm every joint within its limits minus
// joint_margin (one per joint, ~percent of range) along the joint path integrated by (10) on the fine sampling
// from q_initial, and |det J| / prod ||J_i|| >= min_jacobian_ratio (the potential field's singularity test).
// If an end of the path is closer to a limit than min_margin_px (joint_margin), the margin is lowered to half the
// end's margin and the message says so; a point outside the initial image (or q_initial beyond a limit) is
// invalid_input, a point outside the desired image is planning_failed without optimisation.
//
// Gradients (nlopt_slsqp): central finite differences of cost and constraints together, step
// h_i = cbrt(DBL_EPSILON) max(1, |x_i|) ~ 6.1e-6 (x in m / rad), divided by the representable (x+h) - (x-h).
// nlopt_cobyla uses no gradient, and gets each sample's constraints reduced to 4 (2 without an arm): the maxima
// over the image coordinates, the depths, the joints, and the singularity test (its cost per iteration grows
// with the number of constraints: 4 times faster on known_planar than
// with its 720 separate ones).
//
// Output. The best sample-feasible point found (lowest cost; else the least violating one) is sampled at
// n_poses + 1 poses equally spaced in s, the joints integrated by (10) on those poses, and every constraint is
// re-checked at every pose. If the dense check fails while the samples pass, the sampled constraints are
// tightened by a pad (1.5 x the violation + 0.05, in constraint units) and the search restarts from that point
// (at most 3 rounds in all, within max_eval and time_s). A path that breaks a constraint is never a success:
// planning_failed, not_converged (NLopt stopped on max_eval / time_s) or timeout (the Termination fired).
// The Termination bounds all the work: with a finite limit the search (finite-difference gradients polled
// between evaluations) stops early enough to leave time for the dense output (twice a timed 64-pose output
// per 64 poses, plus 1 ms, at most half the time left); the output itself polls the Termination and, once it
// fires, stops (timeout, the poses computed so far kept).
// `iterations` = objective evaluations requested by NLopt (finite-difference evaluations not counted; the
// message gives both). Deterministic: no randomness; only a binding time limit can change the result.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/planner.h"

namespace vsplan {

enum class NloptAlgorithm { kSlsqp, kCobyla };

struct NloptPlannerOptions {
  int max_eval = 3000;          // NLopt objective evaluations, over all rounds (also bounded by the Termination)
  double time_s = 2.0;          // wall time, s (also bounded by the Termination)
  double xtol_rel = 1e-6;       // NLopt relative tolerance on the variables
  double ftol_rel = 0.0;        // NLopt relative tolerance on the cost (0: off, NLopt's default)
  int n_ctrl = 4;               // K, free B-spline control points per component of Y (6 K variables)
  int n_samples = 60;           // m, constraint samples along the path
  std::string cost = "length";  // "length" or "energy"
  double min_margin_px = 20.0;       // image margin, px
  double joint_margin = 0.02;   // joint margin, fraction of each joint's range
  int n_poses = 500;            // output poses - 1
  double min_jacobian_ratio = 5e-3;  // singularity threshold on |det J| / prod ||J_i|| (as potential_field)

  bool IsValid(std::string* error) const;
  static bool FromOptions(const Options& o, NloptPlannerOptions* out, std::string* error);
  static std::vector<std::string> Keys();
  static const OptionTable<NloptPlannerOptions>& Table();  // the rows the above come from (core/options.h)
};

const char* NloptAlgorithmName(NloptAlgorithm a);  // "nlopt_slsqp", "nlopt_cobyla"

// Adds the two planners' specs (names, descriptions, the option table, capabilities) to `registry`, the
// factory of each made by `factory(algorithm)`: nlopt_options.cc, no NLopt header, so that the host declares
// them (planners/register_all.cc) and loads the code, the module vsplan_nlopt, on first use (issue 13).
void AddNloptSpecs(Registry* registry, const std::function<PlannerFactory(NloptAlgorithm)>& factory);
// The same specs with the code itself as their factories (nlopt_planners.cc, in the module).
void RegisterNlopt(Registry* registry);

}  // namespace vsplan
