#include "pipeline/run.h"

#include <cstdio>

#include <time.h>

#include <chrono>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <sstream>

#include <Eigen/Geometry>

#include "core/certificate.h"
#include "core/control.h"
#include "core/limits.h"
#include "core/plugin.h"
#include "estimators/estimators_module.h"
#include "planners/classic/adaptive.h"
#include "planners/classic/broyden.h"
#include "planners/classic/replanning.h"
#include "planners/classic/predictive.h"

namespace vsplan {

namespace {

// Wall time and CPU time of the calling thread since construction, in ms.
class CostClock {
 public:
  CostClock() : wall_(std::chrono::steady_clock::now()), cpu_(ThreadCpuNs()) {}
  double WallMs() const {
    return 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_).count();
  }
  double CpuMs() const { return 1e-6 * static_cast<double>(ThreadCpuNs() - cpu_); }

 private:
  static long long ThreadCpuNs() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<long long>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
  }
  std::chrono::steady_clock::time_point wall_;
  long long cpu_;
};

}  // namespace

bool TruePlane(const Scenario& sc, Eigen::Vector3d* n_star, double* d_star_m) {
  Eigen::Vector3d X[3];
  for (int i = 0; i < 3; ++i) X[i] = sc.desired_T_target.Apply(sc.points_target.col(sc.plane_points[i]));
  Eigen::Vector3d n = (X[1] - X[0]).cross(X[2] - X[0]);
  if (!(n.norm() > 1e-12)) return false;
  n.normalize();
  double d = n.dot(X[0]);  // plane n^T X = d
  if (d < 0.0) {
    n = -n;
    d = -d;
  }
  *n_star = n;
  *d_star_m = d;
  return d > 0.0;
}

namespace {

// The estimators (OpenCV, Ceres) are a module, loaded by the first scenario that needs one (estimators_module.h).
const EstimatorsApi* Estimators(std::string* error) {
  void* entry = ModuleSymbol(kEstimatorsModule, kEstimatorsEntryPoint, error);
  if (entry == nullptr) return nullptr;
  const EstimatorsApi* api = reinterpret_cast<EstimatorsEntry>(entry)(kEstimatorsApiVersion);
  if (api == nullptr) *error = ModuleFileName(kEstimatorsModule) + ": another version of the estimators' table";
  return api;
}

// Section IV: the scaled Euclidean reconstruction from the initial and desired images.
// replanning: from the closed loop's current image (the planar decomposition's rule 4 off, DecompositionOptions).
// other_view: another image of the target (a replan's: the initial one), which decides the planar twofold
// ambiguity (DecompositionOptions::consistent_with).
bool ReconstructUnknownTarget(const Scenario& sc, const EstimatorsApi& est, PlanningProblem* p, std::string* why,
                              bool replanning = false, const ImageVec* other_view = nullptr) {
  const int n = static_cast<int>(sc.points_target.cols());
  bool planar = true;
  {
    Eigen::Vector3d nn;
    double d;
    if (!TruePlane(sc, &nn, &d)) {
      *why = "the plane points are collinear";
      return false;
    }
    for (int j = 0; j < n; ++j) planar = planar && std::abs(nn.dot(sc.desired_T_target.Apply(sc.points_target.col(j))) - d) < 1e-9;
  }
  HomographyOptions hopt;
  if (!planar) {
    // One consistent reconstruction: the decomposition constrained to the epipole of F, then a bundle
    // adjustment of the scaled structure with the estimated intrinsics (estimators/reconstruction.h, issue 16).
    NonPlanarReconstruction r;
    if (!est.reconstruct_non_planar(p->camera, p->initial_image_px, p->desired_image_px, sc.plane_points,
                              NonPlanarOptions{}, &r) &&
        r.status != EstimateStatus::kNotConverged) {
      *why = std::string("non-planar reconstruction: ") + ToString(r.status) + ": " + r.message;
      return false;
    }
    p->initial_scaled = Pose{r.R, r.t_d};
    p->n_star = r.n;
    p->plane_ratios = r.ratios;
    return true;
  }
  Eigen::Matrix3d G;
  {
    HomographyEstimate h;
    if (!est.estimate_homography(p->camera, p->initial_image_px, p->desired_image_px, hopt, &h)) {
      *why = std::string("homography: ") + ToString(h.status) + ": " + h.message;
      return false;
    }
    G = h.G;
  }
  HomographyDecomposition dec;
  DecompositionOptions dopt;
  dopt.fit_in_front = !replanning;
  if (other_view != nullptr) {
    HomographyEstimate h2;
    HomographyDecomposition d2;
    DecompositionOptions o2;
    o2.fit_in_front = false;
    if (est.estimate_homography(p->camera, *other_view, p->desired_image_px, hopt, &h2) &&
        est.decompose_homography(p->camera, h2.G, *other_view, p->desired_image_px, o2, &d2)) {
      for (int k = 0; k < d2.num_candidates; ++k) {
        const HomographyCandidate& c = d2.candidates[k];
        if (c.in_front && c.n.z() > 0.0) dopt.consistent_with.push_back(c.n);
      }
    }
  }
  if (!est.decompose_homography(p->camera, G, p->initial_image_px, p->desired_image_px, dopt, &dec)) {
    *why = std::string("homography decomposition: ") + ToString(dec.status) + ": " + dec.message;
    return false;
  }
  PointVec ratios;
  std::string msg;
  const EstimateStatus st =
      est.plane_distance_ratios(p->camera, dec.R, dec.t_d, dec.n, p->initial_image_px, p->desired_image_px, &ratios, &msg);
  if (st != EstimateStatus::kOk) {
    *why = std::string("ratios (25): ") + ToString(st) + ": " + msg;
    return false;
  }
  ratios.setZero();  // planar: every point is on Pi
  p->initial_scaled = Pose{dec.R, dec.t_d};
  p->n_star = dec.n;
  p->plane_ratios = ratios;
  return true;
}

}  // namespace

PlanningProblem MakeProblem(const Scenario& sc, std::string* setup_error) {
  PlanningProblem p;
  p.camera = sc.camera_estimated;
  p.target_known = true;
  p.points_target = sc.points_target;
  p.desired_T_target = sc.desired_T_target;
  p.desired_T_initial = sc.desired_T_initial;
  const Pose iTo = sc.desired_T_initial.Inverse() * sc.desired_T_target;
  ProjectPoints(sc.camera_true, iTo, sc.points_target, &p.initial_image_px, nullptr);
  ProjectPoints(sc.camera_true, sc.desired_T_target, sc.points_target, &p.desired_image_px, nullptr);
  if (sc.noise.sigma_px > 0.0) {
    // A stream of its own (seed + 1), so that the closed loop's noise does not depend on this draw.
    std::mt19937_64 rng(sc.noise.seed + 1);
    std::normal_distribution<double> g(0.0, sc.noise.sigma_px);
    for (int i = 0; i < p.initial_image_px.size(); ++i) p.initial_image_px(i) += g(rng);
    for (int i = 0; i < p.desired_image_px.size(); ++i) p.desired_image_px(i) += g(rng);
  }
  bool poses_estimated = false;
  if (sc.poses_from_images) {
    // The paper's known-target case: the poses the planner uses are estimated from the measured images with
    // the estimated camera (estimators/pose.h: IPPE / SQPnP / EPnP, then Ceres on the reprojection error).
    // With a wrong camera they differ from the truth, but their images match the measurements.
    PoseEstimate ei, ed;
    const PoseOptions popt;
    std::string error;
    const EstimatorsApi* est = Estimators(&error);
    if (est == nullptr) {
      if (setup_error) *setup_error = "planner.poses: from_images: " + error;
    } else if (!est->estimate_pose(p.camera, sc.points_target, p.initial_image_px, popt, &ei)) {
      if (setup_error) *setup_error = "planner.poses: from_images: the initial pose: " + std::string(ToString(ei.status)) + ": " + ei.message;
    } else if (!est->estimate_pose(p.camera, sc.points_target, p.desired_image_px, popt, &ed)) {
      if (setup_error) *setup_error = "planner.poses: from_images: the desired pose: " + std::string(ToString(ed.status)) + ": " + ed.message;
    } else {
      p.desired_T_target = ed.cTo;
      p.desired_T_initial = ed.cTo * ei.cTo.Inverse();
      poses_estimated = true;
    }
  }
  if (!sc.target_known) {
    Eigen::Vector3d n_true;
    double d_true = 0.0;
    TruePlane(sc, &n_true, &d_true);
    p.d_hat_m = sc.d_hat_m > 0.0 ? sc.d_hat_m : d_true;
    std::string why;
    const EstimatorsApi* est = Estimators(&why);
    if ((est == nullptr || !ReconstructUnknownTarget(sc, *est, &p, &why)) && setup_error && setup_error->empty()) {
      *setup_error = "unknown target: " + why;
    }
    p.target_known = false;
    p.points_target.resize(3, 0);  // the planner never sees the model
  }
  if (sc.has_robot) {
    p.robot = &sc.robot;
    p.q_initial = sc.q_initial;
    p.base_T_desired = sc.base_T_target * sc.desired_T_target.Inverse();
    if (poses_estimated) {
      // What the robot knows: its camera pose at q_initial (the encoders) and the displacement estimated from
      // the images. F* in the base is then bTc(q_initial) * (desired_T_initial)^-1, so that the planner's
      // start (the arm at q_initial) shows the image the estimated poses predict; the true F* would put the
      // start of a joint-space plan off the measured image by the estimation error (51 px at t = 0 on
      // joint_limits err20).
      p.base_T_desired = sc.robot.CameraPose(sc.q_initial) * p.desired_T_initial.Inverse();
    }
  }
  return p;
}

namespace {

// The options planner `name` runs with: planner.options belong to planner.name; another planner keeps only the
// keys it accepts. A key the file gave is carried across the swap (and reported in *unused when dropped); a
// key given by --set is for the planner that runs, so one it does not have is an error.
bool OptionsForPlanner(const Scenario& sc, const Registry& registry, const std::string& name, Options* options,
                       std::vector<std::string>* unused, std::string* error) {
  *unused = sc.unused_keys;
  *options = sc.planner_options;
  if (name == sc.planner) return true;
  *options = registry.AcceptedOptions(name, sc.planner_options);
  const PlannerSpec* spec = registry.Find(name);
  for (const auto& kv : sc.planner_options.values()) {
    if (options->Has(kv.first) || spec == nullptr) continue;
    const bool from_set = std::find(sc.planner_options_set.begin(), sc.planner_options_set.end(), kv.first) !=
                          sc.planner_options_set.end();
    if (from_set) {
      if (error) *error = "--set planner.options." + kv.first + ": " + spec->NoOption(kv.first);
      return false;
    }
    unused->push_back("planner.options." + kv.first);
  }
  return true;
}

// One run's state between its stages: the scenario, the output, the costs of the plan, and how a stage that
// ends the run fills the summary.
struct RunStages {
  const Scenario& sc;
  RunOutput* out;
  const RobotModel* robot;
  double plan_wall_ms = 0.0, plan_cpu_ms = 0.0;

  RunSummary& sum() const { return out->summary; }

  // The harness's costs of the plan (docs/metrics.md). Over budget: more CPU time than planner.max_time_s plus
  // max(10 ms, 5 %) (the tolerance of issue 10).
  void SetCosts() const {
    RunSummary& s = sum();
    s.plan_time_ms = plan_wall_ms;
    s.plan_cpu_ms = plan_cpu_ms;
    const double budget_ms = 1e3 * sc.plan_max_time_s;
    s.over_budget = std::isfinite(budget_ms) && plan_cpu_ms > budget_ms + std::max(10.0, 0.05 * budget_ms) ? 1 : 0;
  }

  // The metrics of a run that ends before the closed loop, with its status and message.
  bool EndWithoutLoop(Status status, const std::string& message) const {
    ComputeMetrics(out->plan, nullptr, sc.camera_estimated, sc.camera_true, robot, out->desired_image_true_px, &sum());
    SetCosts();
    sum().status = status;
    sum().message = message;
    return true;
  }
};

// A path that cannot drive the run (rows of the wrong length, a NaN: MalformedPlan) is dropped before anything
// reads it, so that neither the metrics nor plan.csv see it: a success becomes `planning_failed`, another status
// stays, and the message says what was wrong.
void DropMalformedPath(const PlanningProblem& problem, PlanResult* plan) {
  const std::string why = MalformedPlan(problem, *plan);
  if (why.empty()) return;
  const bool was_success = plan->IsSolutionUsable();
  plan->poses_Y.clear();
  plan->image_px.clear();
  plan->depths.clear();
  plan->joints.clear();
  plan->force_attractive.clear();
  plan->force_visibility.clear();
  plan->force_joints.clear();
  std::string message = std::string("the planner returned ") + (was_success ? "success" : ToString(plan->status)) +
                        " with a malformed path, dropped: " + why;
  if (!plan->message.empty()) message += "; its message: " + plan->message;
  plan->message = message;
  if (was_success) plan->status = Status::kPlanningFailed;
}

// Plans: the problem from the scenario, Solve under the scenario's limits, timed by the harness (wall and CPU
// time of this thread, the same way for every planner: the planner's own figure is not what the tables compare).
void Plan(const Scenario& sc, Planner* planner, RunOutput* out, RunStages* st) {
  std::string setup_error;
  out->problem = MakeProblem(sc, &setup_error);
  Termination term;
  term.max_time_s = sc.plan_max_time_s;
  term.max_iterations = sc.plan_max_iterations;
  const CostClock plan_clock;
  if (setup_error.empty()) {
    out->plan = planner->Solve(out->problem, term);
  } else {
    out->plan = PlanResult{};
    out->plan.status = Status::kPlanningFailed;
    out->plan.message = setup_error;
  }
  st->plan_wall_ms = plan_clock.WallMs();
  st->plan_cpu_ms = plan_clock.CpuMs();
  DropMalformedPath(out->problem, &out->plan);  // the harness's check, outside the planner's time
  ProjectPoints(sc.camera_true, sc.desired_T_target, sc.points_target, &out->desired_image_true_px, nullptr);
}

// The controller's setup from the scenario and the plan; "" or why the desired depths are undefined.
std::string ControllerFor(const Scenario& sc, const RunOutput& out, ControllerSetup* cs) {
  cs->camera = sc.camera_estimated;
  cs->gain = sc.control.gain;
  cs->law = out.plan.control;
  cs->interaction = out.plan.interaction;
  cs->feed_forward = sc.control.feed_forward && out.plan.feed_forward;
  cs->desired_image_px = out.problem.desired_image_px;
  if (sc.target_known) {
    ProjectPoints(sc.camera_estimated, sc.desired_T_target, sc.points_target, nullptr, &cs->desired_depth_m);
  } else {
    // The controller knows no more than the planner: the desired depths of the reconstruction, rho*_j dhat*
    // (rho* by (19) at the desired pose), and no measured depth along the way.
    ScaledScene scene;
    PointVec rho;
    ImageVec s_star;
    const PlanningProblem& p = out.problem;
    if (MakeScaledScene(p.camera, p.n_star, p.desired_image_px, p.plane_ratios, &scene) != EstimateStatus::kOk ||
        PredictImage(scene, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), &s_star, &rho) != EstimateStatus::kOk) {
      return "unknown target: the desired depths of the reconstruction are undefined";
    }
    cs->desired_depth_m = rho * p.d_hat_m;
    cs->depth_from_desired = true;
  }
  cs->points_target = sc.points_target;
  cs->desired_T_target = sc.desired_T_target;
  cs->depth_scale = sc.disturbances.depth_scale;
  cs->depth_bias_m = sc.disturbances.depth_bias_m;
  return "";
}

// The work of the run (core/limits.h), in doubles before any conversion and before the reference is built: a
// reference of at most kMaxSimSteps knots, a run of at most kMaxSimSteps control periods. "" or what is too
// much, with the figures; *max_time the run's time limit.
std::string RunSizeProblem(const Scenario& sc, const PlanResult& plan, ControlLaw law, double* max_time) {
  std::ostringstream too_much;
  *max_time = sc.stop.max_time_s > 0.0 ? sc.stop.max_time_s : 60.0;
  const double knots = std::max<double>(2.0, static_cast<double>(plan.image_px.size()));
  const double ref_duration_s = (knots - 1.0) * sc.control.ReferencePeriod();  // BuildReference's spline
  if (law == ControlLaw::kTracking) *max_time = ref_duration_s + sc.stop.extra_time_s;
  const double periods = std::ceil(*max_time / sc.control.period_s);
  if (law == ControlLaw::kTracking && knots > static_cast<double>(kMaxSimSteps)) {
    too_much << "the plan has " << plan.image_px.size() << " poses, more than the " << kMaxSimSteps
             << " a reference may have (docs/scenario.md, Limits)";
  } else if (!(periods <= static_cast<double>(kMaxSimSteps))) {
    too_much << "the run would take " << periods << " control periods of control.period_s = " << sc.control.period_s << " s (";
    if (law == ControlLaw::kTracking) {
      too_much << "the reference of " << ref_duration_s << " s + stop.extra_time_s = " << sc.stop.extra_time_s << " s";
    } else {
      too_much << (sc.stop.max_time_s > 0.0 ? "stop.max_time_s = " : "the default stop.max_time_s of ") << *max_time << " s";
    }
    too_much << "), more than the " << kMaxSimSteps << " of one run (docs/scenario.md, Limits)";
  }
  return too_much.str();
}

// Issue 26: a known target's plan predicts its images with the estimated camera, so with a calibration error
// (or noise) its first and last images are not the measured s_i and s*, and a loop that tracks it settles away
// from s* (goal_missed). The planned images are moved by the two offsets, blended along the path (a smoothstep
// of k / (N - 1)), so that the reference starts at s_i and ends at s* as measured, as an unknown target's does by
// construction. Offsets below 1e-9 px are left alone (the exact camera without noise: the run is unchanged).
// True when the images moved; *largest_px the larger end offset.
bool AnchorPlanImages(const ImageVec& s_start, const ImageVec& s_end, PlanResult* plan, double* largest_px) {
  const size_t N = plan->image_px.size();
  *largest_px = 0.0;
  if (N == 0 || plan->image_px.dim() != s_start.size() || s_start.size() != s_end.size()) return false;
  const int dim = static_cast<int>(s_start.size());
  const Rows::Row first = plan->image_px.front(), last = plan->image_px.back();
  for (int i = 0; i < dim; ++i) {
    *largest_px = std::max({*largest_px, std::abs(s_start(i) - first(i)), std::abs(s_end(i) - last(i))});
  }
  if (!(*largest_px > 1e-9)) return false;
  const ImageVec d0 = s_start - ImageVec(first), d1 = s_end - ImageVec(last);
  for (size_t k = 0; k < N; ++k) {
    const double x = N > 1 ? static_cast<double>(k) / static_cast<double>(N - 1) : 1.0;
    const double w = x * x * (3.0 - 2.0 * x);
    Rows::MutableRow row = plan->image_px.mutable_row(k);
    for (int i = 0; i < dim; ++i) row(i) += (1.0 - w) * d0(i) + w * d1(i);
  }
  return true;
}

// The tracking law's reference s*(t): the splines of the plan under the timing law (core/timing.h: uniform at
// the scenario's period, or at the period the limits require, or topp), and the certificate of the continuous
// reference (issue 15, docs/metrics.md reference_check). False (with *status, *why) when the run ends here;
// else *note is what the row's message adds.
bool TrackingReference(const Scenario& sc, const RunOutput& out, ReferenceTrajectory* ref, RunSummary* sum,
                       std::string* note, Status* status, std::string* why) {
  const double scale = sc.target_known ? 1.0 : out.problem.d_hat_m;
  *status = Status::kPlanningFailed;
  double ref_period = sc.control.ReferencePeriod();
  std::string timing_note;
  if (!sc.timing.topp && sc.timing.limits.Any() &&
      !UniformPeriodForLimits(out.plan, sc.control.ReferencePeriod(), scale, sc.timing.limits, &ref_period,
                              &timing_note, why)) {
    ref_period = -1.0;  // BuildReference refuses it; the message is why
  }
  if (ref_period < 0.0 || !BuildReference(out.plan, ref_period, ref, why)) return false;
  // timing.law: topp: the same splines, played at the time-optimal p(t).
  if (sc.timing.topp && !TimeOptimalLaw(out.plan, sc.control.ReferencePeriod(), scale, sc.timing.limits,
                                        &ref->time_law, &timing_note, why)) {
    return false;
  }
  if ((sc.timing.topp || sc.timing.limits.Any()) &&
      !(ref->duration_s() + sc.stop.extra_time_s <= kMaxSimSteps * sc.control.period_s)) {
    *status = Status::kInvalidInput;
    *why = "timing: the reference takes " + std::to_string(ref->duration_s()) + " s, more control periods than the " +
           std::to_string(kMaxSimSteps) + " of one run (docs/scenario.md, Limits)";
    return false;
  }
  if (!timing_note.empty()) *note = "timing: " + timing_note.substr(0, timing_note.size() - 2);
  const RobotModel* robot = sc.has_robot ? &sc.robot : nullptr;
  const std::string cert = CertifyReference(ref->image, out.plan.joints, sc.camera_estimated, robot, sum);
  if (!cert.empty()) *note += (note->empty() ? "" : "; ") + cert;
  sum->reference_duration_s = ref->duration_s();
  return true;
}

// control.tracker: predictive (issue 15): the visual predictive tracker that replaces the feed-forward law.
std::unique_ptr<PredictiveTracker> MakePredictiveTracker(const Scenario& sc, const ReferenceTrajectory* ref) {
  PredictiveOptions po;
  po.horizon = sc.control.horizon;
  po.period_s = sc.control.period_s;
  po.latency_periods = std::min(sc.disturbances.latency_periods, 16);
  if (sc.disturbances.max_linear_mps > 0.0) po.max_linear_mps = sc.disturbances.max_linear_mps;
  if (sc.disturbances.max_angular_radps > 0.0) po.max_angular_radps = sc.disturbances.max_angular_radps;
  po.effort_weight = sc.control.effort_weight;
  po.depth_scale = sc.disturbances.depth_scale;
  po.depth_bias_m = sc.disturbances.depth_bias_m;
  return std::make_unique<PredictiveTracker>(sc.camera_estimated, ref, po);
}

// control.jacobian: broyden (issue 12): the feed-forward law with the Broyden-corrected interaction matrix.
std::unique_ptr<BroydenTracker> MakeBroydenTracker(const Scenario& sc, const ControllerSetup& cs,
                                                   const ReferenceTrajectory* ref) {
  BroydenOptions bo;
  bo.gain = cs.gain;
  bo.feed_forward = cs.feed_forward;
  bo.rate = sc.control.broyden_rate;
  bo.min_motion_px = sc.control.broyden_min_motion_px;
  bo.ramp_s = sc.control.ramp_s;
  bo.depth_scale = cs.depth_scale;
  bo.depth_bias_m = cs.depth_bias_m;
  return std::make_unique<BroydenTracker>(cs.camera, ref, bo);
}

// control.jacobian: adaptive (issue 26): the feed-forward law with the intrinsics and depth scale estimated on line.
std::unique_ptr<AdaptiveTracker> MakeAdaptiveTracker(const Scenario& sc, const ControllerSetup& cs,
                                                     const ReferenceTrajectory* ref) {
  AdaptiveOptions ao;
  ao.gain = cs.gain;
  ao.feed_forward = cs.feed_forward;
  ao.min_motion_px = sc.control.adaptive_min_motion_px;
  ao.noise_px = sc.control.adaptive_noise_px;
  ao.prior_percent = sc.control.adaptive_prior_percent;
  ao.ramp_s = sc.control.ramp_s;
  ao.depth_scale = cs.depth_scale;
  ao.depth_bias_m = cs.depth_bias_m;
  return std::make_unique<AdaptiveTracker>(cs.camera, ref, ao);
}

// control.jacobian: adaptive, or auto (the default) where the adaptive law applies: the feed_forward tracker, an
// image every control period and no latency (what the on-line estimate pairs; the reader refuses an explicit
// adaptive otherwise).
bool AdaptiveApplies(const Scenario& sc) {
  if (sc.control.jacobian_adaptive()) return true;
  return sc.control.jacobian == ControlSettings::kJacobianAuto && !sc.control.tracker_predictive &&
         sc.disturbances.latency_periods == 0 && !(sc.disturbances.frame_period_s > 1.5 * sc.control.period_s);
}

// control.replan: on (issue 26): a new plan from the current image, by the run's planner, with the camera the law
// has (the estimated one, or the adaptive tracker's estimate); the reference it gives starts at t and lasts
// duration_s. The known target's current pose comes from the image (the estimators' pose from points); an
// unknown target is reconstructed again from the current and the desired image.
// The replans share the planner's budget: each gets at most control.replan_time_s and what is left of
// planner.max_time_s after the replans before it (thread CPU time of the reconstruction and the plan); none is
// tried once it is spent.
ReplanFunction MakeReplanFunction(const Scenario& sc, const PlanningProblem& base, Planner* planner) {
  auto used_ms = std::make_shared<double>(0.0);
  return [&sc, base, planner, used_ms](double t_s, const ImageVec& s, const Camera& cam, double duration_s,
                                       ReferenceTrajectory* ref, std::string* why) {
    const double left_s = sc.plan_max_time_s - 1e-3 * *used_ms;
    if (!(left_s > 0.0)) {
      *why = "the replans used the planner's budget, planner.max_time_s = " + std::to_string(sc.plan_max_time_s) + " s";
      return false;
    }
    const CostClock clock;
    struct Charge {
      const CostClock& c;
      double* used;
      ~Charge() { *used += c.CpuMs(); }
    } charge{clock, used_ms.get()};
    PlanningProblem p = base;
    p.camera = cam;
    p.initial_image_px = s;
    const EstimatorsApi* est = Estimators(why);
    if (est == nullptr) return false;
    if (!sc.target_known) {
      const ImageVec* other_view = sc.control.replan_other_view ? &base.initial_image_px : nullptr;
      if (!ReconstructUnknownTarget(sc, *est, &p, why, /*replanning=*/true, other_view)) return false;
    } else {
      PoseEstimate e;
      if (!est->estimate_pose(cam, sc.points_target, s, PoseOptions{}, &e)) {
        *why = "the current pose: " + std::string(ToString(e.status)) + ": " + e.message;
        return false;
      }
      p.desired_T_initial = p.desired_T_target * e.cTo.Inverse();
    }
    Termination term;
    term.max_time_s = std::min(left_s, sc.control.replan_time_s);
    term.max_iterations = sc.plan_max_iterations;
    PlanResult plan = planner->Solve(p, term);
    DropMalformedPath(p, &plan);
    if (!plan.IsSolutionUsable() || plan.control != ControlLaw::kTracking) {
      *why = std::string("the new plan: ") + ToString(plan.status) + ": " + plan.message;
      return false;
    }
    double moved = 0.0;
    // The reconstruction's prediction of the current image is off by its residual (tens of px for a non-planar
    // target under a wrong camera): the new reference starts where the image is.
    if (sc.control.replan_anchor) AnchorPlanImages(s, base.desired_image_px, &plan, &moved);
    const double knots = static_cast<double>(std::max<size_t>(2, plan.image_px.size()));
    ReferenceTrajectory fresh;
    if (!BuildReference(plan, duration_s / (knots - 1.0), &fresh, why)) return false;
    fresh.t0_s = t_s;
    *ref = std::move(fresh);
    return true;
  };
}

// Replanning needs the planner's own problem from an image alone: not with an arm (the tracker does not see the
// joints) nor with a timing law other than the uniform one.
bool ReplanApplies(const Scenario& sc) {
  return sc.control.replan && !sc.has_robot && !sc.timing.topp && !sc.timing.limits.Any();
}

// The simulator's setup: the true camera and arm (with the hand-eye error: the arm as it is differs from the
// model the controller and the planner use, *robot_true), the scenario's sections as they are.
SimSetup SimulationFor(const Scenario& sc, const RunOutput& out, const RobotModel* robot, RobotModel* robot_true,
                       double settle_after_s, double time_limit_s) {
  SimSetup sim;
  sim.camera_true = sc.camera_true;
  sim.points_target = sc.points_target;
  sim.desired_T_target = sc.desired_T_target;
  sim.desired_T_initial = sc.desired_T_initial;
  sim.robot = robot;
  if (robot != nullptr) {
    *robot_true = *robot;
    robot_true->set_hand_eye(robot->hand_eye() * sc.disturbances.hand_eye_error);
    sim.robot_true = robot_true;
  }
  sim.base_T_target = sc.base_T_target;
  sim.q_initial = sc.q_initial;
  sim.desired_image_px = out.desired_image_true_px;
  sim.control = sc.control;
  sim.noise = sc.noise;
  sim.stop = sc.stop;
  sim.disturbances = sc.disturbances;
  sim.settle_after_s = settle_after_s;
  sim.time_limit_s = time_limit_s;
  return sim;
}

// The closed loop and the run's metrics, costs, status and message.
void SimulateAndScore(const Scenario& sc, const SimSetup& sim, Controller* controller, const RunStages& st,
                      const std::string& reference_note) {
  RunOutput* out = st.out;
  RunSummary& sum = out->summary;
  const CostClock sim_clock;
  Simulate(sim, controller, &out->record);
  const double sim_wall_ms = sim_clock.WallMs(), sim_cpu_ms = sim_clock.CpuMs();
  out->simulated = true;
  ComputeMetrics(out->plan, &out->record, sc.camera_estimated, sc.camera_true, st.robot, out->desired_image_true_px,
                 &sum);
  st.SetCosts();
  sum.sim_time_ms = sim_wall_ms;
  sum.sim_cpu_ms = sim_cpu_ms;
  sum.status = out->record.status;
  sum.message = out->record.message;
  // Which route the plan took (a planner's escape, a narrowed band...) stays in the row when the run's own
  // message is empty (a success): "plan: ..." as for a refused plan.
  if (sum.message.empty() && !out->plan.message.empty()) sum.message = "plan: " + out->plan.message;
  if (!reference_note.empty()) sum.message += (sum.message.empty() ? "" : "; ") + reference_note;
}

}  // namespace

// One run, stage by stage: the planner and its options, the plan, the controller, the size of the run, the
// reference (tracking law), the tracker, the closed loop and its metrics. A stage that ends the run fills the
// summary with the metrics of what exists (EndWithoutLoop); false only for an error of the caller's input.
bool RunScenario(const Scenario& sc, const Registry& registry, const std::string& planner_name, RunOutput* out,
                 std::string* error) {
  const std::string name = planner_name.empty() ? sc.planner : planner_name;
  Options options;
  std::vector<std::string> unused;
  if (!OptionsForPlanner(sc, registry, name, &options, &unused, error)) return false;
  // A scenario that needs the estimators needs their module: its absence is the installation's fault, not the run's.
  if ((sc.poses_from_images || !sc.target_known) && Estimators(error) == nullptr) {
    *error = "the estimators (planner.poses: from_images, or an unknown target): " + *error;
    return false;
  }
  auto planner = registry.Create(name, options, error);
  if (!planner) return false;
  RunStages st{sc, out, sc.has_robot ? &sc.robot : nullptr};
  // What a previous run left in *out: cleared, the storage kept.
  out->record.Clear();
  out->reference.image.Clear();
  out->reference.depth.Clear();
  out->reference.time_law = TimeLaw{};
  out->reference.t0_s = 0.0;
  out->summary = RunSummary{};
  Plan(sc, planner.get(), out, &st);
  RunSummary& sum = out->summary;
  sum.scenario = sc.name;
  sum.planner = name;
  sum.options = options.ToString();
  sum.unused_keys = unused;
  out->simulated = false;
  if (!out->plan.IsSolutionUsable()) return st.EndWithoutLoop(out->plan.status, "plan: " + out->plan.message);

  ControllerSetup cs;
  const std::string depth_problem = ControllerFor(sc, *out, &cs);
  if (!depth_problem.empty()) return st.EndWithoutLoop(Status::kPlanningFailed, depth_problem);
  double max_time = 0.0, settle = 0.0;
  const std::string too_much = RunSizeProblem(sc, out->plan, cs.law, &max_time);
  if (!too_much.empty()) return st.EndWithoutLoop(Status::kInvalidInput, too_much);
  ReferenceTrajectory& ref = out->reference;
  std::string reference_note;
  std::unique_ptr<PredictiveTracker> predictive;
  std::unique_ptr<BroydenTracker> broyden;
  std::unique_ptr<AdaptiveTracker> adaptive;
  std::unique_ptr<ReplanningTracker> replanning;
  if (cs.law == ControlLaw::kTracking) {
    Status status = Status::kPlanningFailed;
    std::string why;
    double anchored_px = 0.0;
    const bool anchored = sc.target_known && sc.poses_from_images && out->plan.control == ControlLaw::kTracking &&
                          AnchorPlanImages(out->problem.initial_image_px, out->problem.desired_image_px, &out->plan,
                                           &anchored_px);
    if (!TrackingReference(sc, *out, &ref, &sum, &reference_note, &status, &why)) return st.EndWithoutLoop(status, why);
    if (anchored && anchored_px > sc.stop.convergence_px) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "reference anchored to the measured images (its ends moved by up to %.3g px)", anchored_px);
      reference_note += (reference_note.empty() ? "" : "; ") + std::string(buf);
    }
    cs.reference = &ref;
    settle = ref.duration_s();
    max_time = ref.duration_s() + sc.stop.extra_time_s;
    if (sc.control.tracker_predictive) {
      predictive = MakePredictiveTracker(sc, &ref);
      cs.tracker = predictive.get();
    } else if (sc.control.jacobian_broyden()) {
      broyden = MakeBroydenTracker(sc, cs, &ref);
      cs.tracker = broyden.get();
    } else if (AdaptiveApplies(sc)) {
      adaptive = MakeAdaptiveTracker(sc, cs, &ref);
      cs.tracker = adaptive.get();
    }
    if (ReplanApplies(sc)) {
      ReplanOptions ro;
      ro.gain = cs.gain;
      ro.feed_forward = cs.feed_forward;
      ro.depth_scale = cs.depth_scale;
      ro.depth_bias_m = cs.depth_bias_m;
      ro.error_px = sc.control.replan_error_px;
      ro.min_interval_s = sc.control.replan_interval_s;
      ro.max_replans = sc.control.replan_max;
      std::function<Camera()> camera_now;
      if (adaptive) camera_now = [a = adaptive.get()] { return a->camera(); };
      replanning = std::make_unique<ReplanningTracker>(cs.camera, &ref, MakeReplanFunction(sc, out->problem, planner.get()),
                                                       ro, cs.tracker, std::move(camera_now));
      cs.tracker = replanning.get();
    }
  }
  Controller controller(cs);
  controller.SetInitialPose(sc.desired_T_initial.Inverse() * sc.desired_T_target);
  RobotModel robot_true;
  const SimSetup sim = SimulationFor(sc, *out, st.robot, &robot_true, settle, max_time);
  SimulateAndScore(sc, sim, &controller, st, reference_note);
  if (replanning && replanning->replans() + replanning->failed_replans() > 0) {
    std::string& m = out->summary.message;
    m += (m.empty() ? "" : "; ") + std::string("replanned ") + std::to_string(replanning->replans()) + " times";
    if (replanning->failed_replans() > 0) {
      m += " (" + std::to_string(replanning->failed_replans()) + " failed, the last: " + replanning->last_failure() + ")";
    }
  }
  return true;
}

}  // namespace vsplan
