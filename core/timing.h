// Timing law of the planned path (issue 15, part 2). The planner fixes the path; the timing law chooses how
// fast to traverse it. `uniform` is the paper's: one planned pose every T. `topp` is the time-optimal
// parameterisation under velocity and acceleration limits by the reachability analysis of TOPP-RA (H. Pham and
// Q.-C. Pham, "A new approach to time-optimal path parameterization based on reachability analysis", IEEE
// T-RO 2018), written here (no Debian package has it).
//
// The path parameter p is the reference spline's own clock (p_k = k T at planned pose k, T the knot spacing):
// every quantity q (image, camera position and orientation, joints) is a natural cubic spline in p through the
// planned samples, so q' = dq/dp and q'' at the knots are exact. With x = pdot^2 and u = pddot, a velocity is
// q' pdot and an acceleration q' u + q'' x: every limit is linear in (u, x) (a u + b x + c <= 0), and
// x_{k+1} = x_k + 2 (p_{k+1} - p_k) u_k on each stage.
#pragma once

#include <string>
#include <vector>

#include "core/planner.h"
#include "core/spline.h"

namespace vsplan {

// Limits of the `topp` timing law (scenario section `timing`, docs/scenario.md); 0 means none.
struct TimingLimits {
  double max_linear_mps = 0.0;      // ||camera centre velocity||, m/s
  double max_angular_radps = 0.0;   // ||camera angular velocity||, rad/s
  double max_linear_mps2 = 0.0;     // camera centre acceleration, m/s^2, on each axis of F* to 1/sqrt(3) of
                                    // this (so that the norm is at most this)
  double max_angular_radps2 = 0.0;  // angular acceleration, rad/s^2, each camera axis to 1/sqrt(3) of this
  double max_joint_velocity = 0.0;      // |qdot_i|, rad/s (m/s for a prismatic joint), with an arm
  double max_joint_acceleration = 0.0;  // |qddot_i|, rad/s^2
  double max_image_speed_pxps = 0.0;    // ||ds_j/dt|| of every planned point, px/s
  bool IsValid(std::string* error) const;  // finite and >= 0; at least one velocity limit > 0
  bool Any() const;
};

// One linear constraint a u + b x + c <= 0 on a stage.
struct StageConstraint {
  double a, b, c;
};

// The path as the timing law sees it: stage k at path parameter p[k] (s on the spline's clock), with its
// constraints. Built from a plan by BuildTimingPath.
struct TimingPath {
  std::vector<double> p;                              // K stages, increasing
  std::vector<std::vector<StageConstraint>> stages;   // K lists
};

// The constraints of `limits` along the plan's splines (knot spacing period_s): the image velocity of every
// point, the camera's velocity and acceleration (from plan.poses_Y; translation in metres after multiplying by
// translation_scale, d-hat* for an unknown target), the joints' (from plan.joints). A limit on a quantity the
// plan lacks (image_line has no poses) is not applied; *note says which. False with *error for a plan of
// fewer than 2 poses or a spline error.
bool BuildTimingPath(const PlanResult& plan, double period_s, double translation_scale, const TimingLimits& limits,
                     TimingPath* path, std::string* note, std::string* error);

// The time law p(t): stages at p_k reached at t_k with pdot_k = sqrt(x_k), constant pddot u_k on each stage.
class TimeLaw {
 public:
  bool active() const { return !t_.empty(); }
  double duration_s() const { return t_.empty() ? 0.0 : t_.back(); }
  // p(t) and pdot(t); held at the ends (p(0) before 0, the last p with pdot = 0 after the end).
  void Map(double t_s, double* p, double* pdot) const;
  const std::vector<double>& t() const { return t_; }
  const std::vector<double>& p() const { return p_; }
  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& u() const { return u_; }
  // Sets the law from the stages and the squared speeds (x[0] = x[K-1] = 0 allowed); false if a stage
  // would take no time or forever.
  bool Set(const std::vector<double>& p, const std::vector<double>& x, std::string* error);

 private:
  std::vector<double> p_, x_, u_, t_;
};

// TOPP-RA: backward pass (the controllable sets K_k, from x = 0 at the end), forward greedy pass (largest u_k
// that stays controllable, from x = 0 at the start). False with *error when the start is not controllable
// (contradictory limits). No heap beyond the output vectors and one vector of K intervals.
bool ToppRa(const TimingPath& path, TimeLaw* law, std::string* error);

// The uniform period T that respects the same limits at every knot (velocity q'/T, acceleration q''/T^2 with
// pdot = 1 on the spline's clock, the paper's timing played at the slowest speed the limits require): the
// "uniform timing at the same peak speeds" to compare a topp law with. Returns the factor f >= 0 by which the
// spline's clock must be slowed (T_uniform = f * period_s; 0 when no limit is active).
double UniformSlowdown(const TimingPath& path);

// The largest violation of the path's constraints by the law at its stages: max over stages and constraints
// of (a u + b x + c) / max(|c|, 1e-300), a fraction of the limit (<= 0: every limit is respected).
double MaxRelativeViolation(const TimingPath& path, const TimeLaw& law);

// timing.law: uniform with limits: the knot spacing f * period_s at which the uniform law meets the limits at
// its peak (UniformSlowdown); period_s when no limit applies. False with *error as BuildTimingPath.
bool UniformPeriodForLimits(const PlanResult& plan, double period_s, double translation_scale,
                            const TimingLimits& limits, double* period_out, std::string* note, std::string* error);

// BuildTimingPath then ToppRa: the topp law of a plan (what RunScenario calls with timing.law: topp).
bool TimeOptimalLaw(const PlanResult& plan, double period_s, double translation_scale, const TimingLimits& limits,
                    TimeLaw* law, std::string* note, std::string* error);

}  // namespace vsplan
