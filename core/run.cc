#include "core/run.h"

#include <random>

#include "core/control.h"

namespace vsplan {

PlanningProblem MakeProblem(const Scenario& sc) {
  PlanningProblem p;
  p.camera = sc.camera_estimated;
  p.target_known = true;
  p.points_target = sc.points_target;
  p.desired_T_target = sc.desired_T_target;
  p.initial_in_desired = sc.initial_in_desired;
  const Pose iTo = sc.initial_in_desired.Inverse() * sc.desired_T_target;
  ProjectPoints(sc.camera_true, iTo, sc.points_target, &p.initial_image_px, nullptr);
  ProjectPoints(sc.camera_true, sc.desired_T_target, sc.points_target, &p.desired_image_px, nullptr);
  if (sc.noise_sigma_px > 0.0) {
    // A stream of its own (seed + 1), so that the closed loop's noise does not depend on this draw.
    std::mt19937_64 rng(sc.noise_seed + 1);
    std::normal_distribution<double> g(0.0, sc.noise_sigma_px);
    for (int i = 0; i < p.initial_image_px.size(); ++i) p.initial_image_px(i) += g(rng);
    for (int i = 0; i < p.desired_image_px.size(); ++i) p.desired_image_px(i) += g(rng);
  }
  if (sc.poses_from_images) {
    // The paper's known-target case: the poses the planner uses are estimated from the measured images with
    // the estimated camera (Gauss-Newton on the reprojection error from the given poses). With a wrong
    // camera they differ from the truth, but their images match the measurements.
    Pose iTo_est = iTo, dTo_est = sc.desired_T_target;
    if (RefinePoseGaussNewton(p.camera, sc.points_target, p.initial_image_px, &iTo_est, 50) &&
        RefinePoseGaussNewton(p.camera, sc.points_target, p.desired_image_px, &dTo_est, 50)) {
      p.desired_T_target = dTo_est;
      p.initial_in_desired = dTo_est * iTo_est.Inverse();
    }
  }
  if (sc.has_robot) {
    p.robot = &sc.robot;
    p.q_initial = sc.q_initial;
    p.base_T_desired = sc.base_T_target * sc.desired_T_target.Inverse();
  }
  return p;
}

bool RunScenario(const Scenario& sc, const Registry& registry, const std::string& planner_name, RunOutput* out,
                 std::string* error) {
  const std::string name = planner_name.empty() ? sc.planner : planner_name;
  // planner.options belong to planner.name; another planner keeps only the keys it accepts.
  const Options options = name == sc.planner ? sc.planner_options : registry.AcceptedOptions(name, sc.planner_options);
  auto planner = registry.Create(name, options, error);
  if (!planner) return false;
  out->problem = MakeProblem(sc);
  Termination term;
  term.max_time_s = sc.plan_max_time_s;
  term.max_iterations = sc.plan_max_iterations;
  out->plan = planner->Solve(out->problem, term);
  ProjectPoints(sc.camera_true, sc.desired_T_target, sc.points_target, &out->desired_image_true_px, nullptr);

  RunSummary& sum = out->summary;
  sum.scenario = sc.name;
  sum.planner = name;
  sum.options = options.ToString();
  const RobotModel* robot = sc.has_robot ? &sc.robot : nullptr;
  out->simulated = false;
  if (!out->plan.IsSolutionUsable()) {
    ComputeMetrics(out->plan, nullptr, sc.camera_estimated, sc.camera_true, robot, out->desired_image_true_px, &sum);
    sum.status = out->plan.status;
    sum.message = "plan: " + out->plan.message;
    return true;
  }

  ReferenceTrajectory ref;
  ControllerSetup cs;
  cs.camera = sc.camera_estimated;
  cs.gain = sc.gain;
  cs.law = out->plan.control;
  cs.interaction = out->plan.interaction;
  cs.feed_forward = sc.feed_forward && out->plan.feed_forward;
  cs.desired_image_px = out->problem.desired_image_px;
  ProjectPoints(sc.camera_estimated, sc.desired_T_target, sc.points_target, nullptr, &cs.desired_depth_m);
  cs.points_target = sc.points_target;
  cs.desired_T_target = sc.desired_T_target;
  cs.depth_scale = sc.disturbances.depth_scale;
  cs.depth_bias_m = sc.disturbances.depth_bias_m;
  double settle = 0.0, max_time = sc.max_time_s > 0.0 ? sc.max_time_s : 60.0;
  if (cs.law == ControlLaw::kTracking) {
    std::string why;
    if (!BuildReference(out->plan, sc.period_s, &ref, &why)) {
      sum.status = Status::kPlanningFailed;
      sum.message = why;
      ComputeMetrics(out->plan, nullptr, sc.camera_estimated, sc.camera_true, robot, out->desired_image_true_px, &sum);
      return true;
    }
    cs.reference = &ref;
    settle = ref.duration_s();
    max_time = ref.duration_s() + sc.extra_time_s;
  }
  Controller controller(cs);
  controller.SetInitialPose(sc.initial_in_desired.Inverse() * sc.desired_T_target);

  SimSetup sim;
  sim.camera_true = sc.camera_true;
  sim.points_target = sc.points_target;
  sim.desired_T_target = sc.desired_T_target;
  sim.initial_in_desired = sc.initial_in_desired;
  sim.robot = robot;
  // Hand-eye error: the arm as it is differs from the model the controller (and the planner) use.
  RobotModel robot_true;
  if (robot != nullptr) {
    robot_true = *robot;
    robot_true.set_hand_eye(robot->hand_eye() * sc.disturbances.hand_eye_error);
    sim.robot_true = &robot_true;
  }
  sim.disturbances = sc.disturbances;
  sim.base_T_target = sc.base_T_target;
  sim.q_initial = sc.q_initial;
  sim.period_s = sc.period_s;
  sim.noise_sigma_px = sc.noise_sigma_px;
  sim.noise_seed = sc.noise_seed;
  sim.convergence_px = sc.convergence_px;
  sim.desired_image_px = out->desired_image_true_px;
  sim.settle_after_s = settle;
  sim.max_time_s = max_time;
  out->record = Simulate(sim, &controller);
  out->simulated = true;
  ComputeMetrics(out->plan, &out->record, sc.camera_estimated, sc.camera_true, robot, out->desired_image_true_px,
                 &sum);
  sum.status = out->record.status;
  sum.message = out->record.message;
  return true;
}

}  // namespace vsplan
