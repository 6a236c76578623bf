// Scenario files (YAML): everything one run needs. Every key, its unit and its default: docs/scenario.md.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/camera.h"
#include "core/geometry.h"
#include "core/options.h"
#include "core/robot.h"
#include "core/timing.h"
#include "core/types.h"

namespace vsplan {

// Disturbances of the closed loop (docs/simulation.md). Every default means "none" and leaves a run
// bit-identical to a run without the key.
struct Disturbances {
  double depth_scale = 1.0;   // `disturbances.depth_scale`: depths used by the controllers = scale * Z + bias
  double depth_bias_m = 0.0;  // `disturbances.depth_bias_m`
  Pose hand_eye_error;        // `disturbances.hand_eye_error`: true eMc = estimated eMc * error
  double frame_period_s = 0.0;  // `disturbances.frame_period_s`: a new image every this long (0: every period)
  int latency_periods = 0;      // `disturbances.latency_periods`: the image used at step k is from step k - this
  // Velocity and acceleration limits (0: none). Camera limits act on the commanded twist; joint limits on
  // qdot = J^+ Tc. `limit_mode`: scale (the whole vector, keeping its direction) or clip (each axis).
  double max_linear_mps = 0.0, max_angular_radps = 0.0, max_joint_velocity = 0.0;  // rad/s or m/s per joint
  double max_linear_mps2 = 0.0, max_angular_radps2 = 0.0, max_joint_acceleration = 0.0;
  bool limit_clip = false;      // false: scale (default), true: clip per axis
};

// The sections the closed loop consumes as they are (the scenario holds them, Simulate takes them): a key of
// one is a field with its default here, a row of its reader (core/scenario.cc) and its use.

// `control`: the control loop.
struct ControlSettings {
  double gain = 1.0;            // `control.gain`, lambda, 1/s
  double period_s = 0.04;       // `control.period_s`, sampling period of the control loop
  // `control.reference_period_s`: time between two planned poses on the reference s*(t), the spline knot
  // spacing (the paper's T); 0 (default) means period_s. Larger values play the same path more slowly.
  double reference_period_s = 0.0;
  bool feed_forward = true;     // `control.feed_forward`: the Lhat^+ ds*/dt term of the tracking law
  // `control.ramp_s`: soft start; the commanded twist is scaled by min(1, t / ramp_s), so the camera starts
  // from rest instead of jumping to the law's first twist (0, default: no ramp).
  double ramp_s = 0.0;
  // `control.tracker` (issue 15): feed_forward (the paper's tracking law, default) or predictive (the visual
  // predictive tracker, planners/classic/predictive.h) with `control.horizon` twists and `control.effort_weight`.
  bool tracker_predictive = false;
  int horizon = 5;              // `control.horizon`: N, the twists the predictive tracker optimises each period
  double effort_weight = 1.0;   // `control.effort_weight`: mu, its weight on the change of twist
  // `control.jacobian` (issue 12): model (default, the paper's Lhat) or broyden (Lhat plus a correction learned
  // from the image motion, planners/classic/broyden.h), with `control.broyden_rate` (in (0, 1]) and
  // `control.broyden_min_motion_px` (predicted image motion of a baseline before each update, px; 0: each period).
  // `control.jacobian: adaptive` (issue 26): the model's form with the intrinsics and the depth scale estimated
  // on line (planners/classic/adaptive.h), with `control.adaptive_min_motion_px`, `adaptive_noise_px` and
  // `adaptive_prior_percent`.
  // The default, auto (3), is adaptive where it applies (the feed_forward tracker, an image every period, no
  // latency) and model elsewhere; an explicit broyden or adaptive where it does not apply is refused.
  static constexpr int kJacobianModel = 0, kJacobianBroyden = 1, kJacobianAdaptive = 2, kJacobianAuto = 3;
  int jacobian = kJacobianAuto;   // issue 26: the default that wins across the families (docs/simulation.md)
  double broyden_rate = 0.5;
  double broyden_min_motion_px = 5.0;
  double adaptive_min_motion_px = 5.0;
  double adaptive_noise_px = 1.0;
  double adaptive_prior_percent = 50.0;
  // `control.replan` (issue 26): off, or on: a new plan from the current measured image whenever some point is
  // farther than `control.replan_error_px` from s*(t), at most once per `control.replan_interval_s` and
  // `control.replan_max` times (planners/classic/replanning.h).
  bool replan = true;
  double replan_error_px = 10.0;
  double replan_interval_s = 1.0;
  int replan_max = 100;
  double replan_time_s = 1.0;   // `control.replan_time_s`: the planner's time budget of one replan, s
  // `control.replan_anchor`: a new reference starts at the measured image (the offset of the reconstruction's
  // prediction blended out along the path, AnchorPlanImages in pipeline/run.cc); off: at the prediction.
  bool replan_anchor = true;
  // `control.replan_other_view`: on: a planar target's replan decides the twofold ambiguity of its decomposition
  // by the initial image (the normal common to both image pairs); off (default: no measured gain on the families,
  // docs/simulation.md): by the normal prior alone.
  bool replan_other_view = false;
  bool jacobian_broyden() const { return jacobian == kJacobianBroyden; }
  bool jacobian_adaptive() const { return jacobian == kJacobianAdaptive; }
  double ReferencePeriod() const { return reference_period_s > 0.0 ? reference_period_s : period_s; }
};

// `noise`: what the camera adds to every measurement.
struct NoiseSettings {
  double sigma_px = 0.0;        // `noise.sigma_px`: Gaussian pixel noise on every measurement
  std::uint64_t seed = 1;       // `noise.seed`
  bool quantise = false;        // `noise.quantise`: measurements rounded to whole pixels (after the noise)
};

// `stop`: when a run ends.
struct StopSettings {
  double convergence_px = 0.5;  // `stop.convergence_px`: success when every point is this close to s*
  double extra_time_s = 20.0;   // `stop.extra_time_s`: time allowed after the reference ends
  double max_time_s = 0.0;      // `stop.max_time_s`: hard limit for unplanned controllers (0: 60 s)
  double max_wall_s = 600.0;    // `stop.max_wall_s`: wall-clock limit of the simulation, s (0: none): timeout
};

// `timing` (issue 15, core/timing.h): how fast the reference traverses the planned path.
struct TimingSettings {
  // `timing.law`: uniform (default, one planned pose every reference period, or slower when a limit is
  // given) or topp (time-optimal along the path under the limits).
  bool topp = false;
  TimingLimits limits;          // `timing.max_*` (0: none)
};

struct Scenario {
  std::string source;       // file the scenario came from (for messages)
  std::string name;         // `name`, default: the file's stem
  std::string description;  // `description`, free text

  Camera camera_true;       // `camera`: the camera the simulator observes with
  Camera camera_estimated;  // `estimated_camera`: what planners and controllers use (default: the true one)

  std::string target_kind;  // `target.kind`: planar4 | three_planes9 | points
  Points3 points_target;    // model points in F_o, metres
  // `target.known` (default true). false: the planner sees only the two images (section IV); the plane Pi is
  // the plane of all the points (planar target) or of `target.plane_points` (three 1-based point numbers,
  // default 1 2 3), and `target.d_hat_m` is the planner's estimate of d* (default 0: the true d*).
  bool target_known = true;
  std::array<int, 3> plane_points{{0, 1, 2}};  // 0-based here
  double d_hat_m = 0.0;

  Pose desired_T_target;    // `desired`: the target in the desired camera frame, *T_o
  Pose desired_T_initial;  // `initial`: the initial camera in the desired camera frame (R_i, t_i)

  bool has_robot = false;   // `robot.model` != none
  RobotModel robot;
  Joints q_initial = Joints::Zero();  // `robot.q_initial_rad`, or solved by IK from `robot.target_in_base`
  Pose base_T_target;                 // the target in the robot base frame (derived when q_initial is given)

  std::string planner = "potential_field";  // `planner.name`
  Options planner_options;                  // `planner.options` (a flat map, values as strings)
  // The planner.options keys that came from an override (--set): a run that swaps the planner for one
  // without such a key refuses it (RunScenario), where a key of the file is only reported in unused_keys.
  std::vector<std::string> planner_options_set;
  // Keys of the file that the run does not use (planner options dropped by a planner swap, e.g. by a suite),
  // as "planner.options.KEY": copied into RunSummary::unused_keys.
  std::vector<std::string> unused_keys;
  double plan_max_time_s = 30.0;            // `planner.max_time_s`
  long plan_max_iterations = 1000000;       // `planner.max_iterations`
  // `planner.poses`: auto (default), given (the planner knows the initial and desired poses of the file) or
  // from_images (they are estimated from the measured images with the estimated camera, as the paper did).
  // auto is from_images for a known target whose estimated camera differs from the true one (issue 26: given
  // poses then make the reference end at the estimated camera's prediction, not at the measured s*), else given.
  bool poses_from_images = false;

  // Plausibility warnings (docs/scenario.md, "Plausibility warnings"; issue 25, finding 9): values that are valid
  // but outside every plausible range, a unit slip more likely than an intent ("KEY: message"). Not a refusal:
  // LoadScenario writes each as a warning (LogWarn), a suite once per file item and variant; the run is the same.
  std::vector<std::string> warnings;

  ControlSettings control;      // `control`
  NoiseSettings noise;          // `noise`
  StopSettings stop;            // `stop`
  Disturbances disturbances;    // `disturbances`
  TimingSettings timing;        // `timing`

  bool IsValid(std::string* error) const;
};

// The first line of a file `vsplan generate` writes starts with this (bench/generate.h, kGeneratedHeader): its
// values are machine-written degrees, so the radians rule of the plausibility warnings is not applied to it.
constexpr const char* kGeneratedScenarioHeader = "# Generated by: vsplan generate ";

// The plausibility warnings of a scenario read from its values (control.period_s outside [1e-4, 1] s, control.gain
// x control.period_s > 1, a translation beyond 20 m): "KEY: message". The loader adds these to the radians rule
// of theta_u_deg, which needs the file's text (Scenario::warnings).
std::vector<std::string> PlausibilityWarnings(const Scenario& sc);

// Parses `path`, applies the overrides ("key.path=value", as given to --set) on the YAML tree before reading
// it, and validates. On failure returns false and sets *error to one line "FILE: KEY: problem". The file's size
// is capped before it is read and its YAML's depth and scalars before it is parsed (core/limits.h). Writes
// each of Scenario::warnings as a warning "FILE: KEY: message" (LogWarn).
bool LoadScenario(const std::string& path, const std::vector<std::string>& overrides, Scenario* out,
                  std::string* error);
// The same from YAML text (tests); `source` names it in messages.
bool LoadScenarioFromString(const std::string& yaml, const std::string& source,
                            const std::vector<std::string>& overrides, Scenario* out, std::string* error);

// The built-in targets (metres, in F_o): the paper's planar square of 4 points (side `size_m`, centred,
// Z = 0) and 9 points on three planes.
Points3 PlanarFourPoints(double size_m);
Points3 ThreePlanesNinePoints(double size_m);

}  // namespace vsplan
