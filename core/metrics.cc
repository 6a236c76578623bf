#include "core/metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/text.h"

namespace vsplan {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Shortest round-trip form ("" for NaN and infinities): runs.csv holds the metrics exactly.
std::string Num(double v) { return ShortestNumber(v); }

double SegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double L2 = ab.squaredNorm();
  const double u = L2 > 0.0 ? std::min(1.0, std::max(0.0, (p - a).dot(ab) / L2)) : 0.0;
  return (p - (a + u * ab)).norm();
}

double MaxPointDistance(const ImageVec& a, const ImageVec& b) {
  double m = 0.0;
  for (int j = 0; j < a.size() / 2; ++j) m = std::max(m, (a.segment<2>(2 * j) - b.segment<2>(2 * j)).norm());
  return m;
}
}  // namespace

RunSummary::RunSummary()
    : planned_min_margin_px(kNaN), tracked_min_margin_px(kNaN), planned_min_joint_margin(kNaN),
      tracked_min_joint_margin(kNaN), reference_min_margin_px(kNaN), reference_min_joint_margin(kNaN),
      reference_duration_s(kNaN),
      max_tracking_error_px(kNaN), rms_tracking_error_px(kNaN),
      final_error_px(kNaN), max_line_deviation_px(kNaN), camera_path_length_m(kNaN), camera_rotation_deg(kNaN), straightness(kNaN),
      max_twist_error(kNaN), plan_time_ms(kNaN), plan_cpu_ms(kNaN), sim_time_ms(kNaN), sim_cpu_ms(kNaN) {}

std::vector<std::pair<std::string, std::string>> RunSummary::Columns() const {
  return {{"status", ToString(status)},
          {"plan_status", ToString(plan_status)},
          {"plan_check", ToString(plan_check)},
          {"reference_check", ToString(reference_check)},
          {"planned_min_margin_px", Num(planned_min_margin_px)},
          {"tracked_min_margin_px", Num(tracked_min_margin_px)},
          {"planned_min_joint_margin", Num(planned_min_joint_margin)},
          {"tracked_min_joint_margin", Num(tracked_min_joint_margin)},
          {"reference_min_margin_px", Num(reference_min_margin_px)},
          {"reference_min_joint_margin", Num(reference_min_joint_margin)},
          {"reference_duration_s", Num(reference_duration_s)},
          {"max_tracking_error_px", Num(max_tracking_error_px)},
          {"rms_tracking_error_px", Num(rms_tracking_error_px)},
          {"final_error_px", Num(final_error_px)},
          {"max_line_deviation_px", Num(max_line_deviation_px)},
          {"camera_path_length_m", Num(camera_path_length_m)},
          {"camera_rotation_deg", Num(camera_rotation_deg)},
          {"straightness", Num(straightness)},
          {"max_twist_error", Num(max_twist_error)},
          {"plan_time_ms", Num(plan_time_ms)},
          {"plan_cpu_ms", Num(plan_cpu_ms)},
          {"over_budget", std::to_string(over_budget)},
          {"sim_time_ms", Num(sim_time_ms)},
          {"sim_cpu_ms", Num(sim_cpu_ms)},
          {"n_poses", std::to_string(n_poses)},
          {"iterations", std::to_string(iterations)}};
}

const char* ToString(PlanCheck c) {
  switch (c) {
    case PlanCheck::kOk: return "ok";
    case PlanCheck::kLeavesImage: return "leaves_image";
    case PlanCheck::kJointLimit: return "joint_limit";
    case PlanCheck::kNone: return "none";
  }
  return "none";
}

const char* ToString(ReferenceCheck c) {
  switch (c) {
    case ReferenceCheck::kOk: return "ok";
    case ReferenceCheck::kLeavesImage: return "leaves_image";
    case ReferenceCheck::kJointLimit: return "joint_limit";
    case ReferenceCheck::kNone: return "none";
  }
  return "none";
}

const std::vector<MetricSpec>& MetricSpecs() {
  using D = Direction;
  static const std::vector<MetricSpec> specs = {
      {"status", "-", D::kNeither, "status"},
      {"plan_status", "-", D::kNeither, "status"},
      {"plan_check", "-", D::kNeither, "status"},
      {"reference_check", "-", D::kNeither, "status"},
      {"planned_min_margin_px", "px", D::kHigherIsBetter, "quality"},
      {"tracked_min_margin_px", "px", D::kHigherIsBetter, "quality"},
      {"planned_min_joint_margin", "-", D::kHigherIsBetter, "quality"},
      {"tracked_min_joint_margin", "-", D::kHigherIsBetter, "quality"},
      {"reference_min_margin_px", "px", D::kHigherIsBetter, "quality"},
      {"reference_min_joint_margin", "-", D::kHigherIsBetter, "quality"},
      {"reference_duration_s", "s", D::kLowerIsBetter, "quality"},
      {"max_tracking_error_px", "px", D::kLowerIsBetter, "quality"},
      {"rms_tracking_error_px", "px", D::kLowerIsBetter, "quality"},
      {"final_error_px", "px", D::kLowerIsBetter, "quality"},
      {"max_line_deviation_px", "px", D::kLowerIsBetter, "quality"},
      {"camera_path_length_m", "m", D::kLowerIsBetter, "quality"},
      {"camera_rotation_deg", "deg", D::kLowerIsBetter, "quality"},
      {"straightness", "-", D::kLowerIsBetter, "quality"},
      {"max_twist_error", "m/s, rad/s", D::kLowerIsBetter, "quality"},
      {"plan_time_ms", "ms", D::kLowerIsBetter, "cost"},
      {"plan_cpu_ms", "ms", D::kLowerIsBetter, "cost"},
      {"over_budget", "-", D::kNeither, "cost"},
      {"sim_time_ms", "ms", D::kLowerIsBetter, "cost"},
      {"sim_cpu_ms", "ms", D::kLowerIsBetter, "cost"},
      {"n_poses", "poses", D::kNeither, "cost"},
      {"iterations", "-", D::kNeither, "cost"},
  };
  return specs;
}

const MetricSpec* FindMetricSpec(const std::string& name) {
  for (const auto& m : MetricSpecs()) {
    if (name == m.name) return &m;
  }
  return nullptr;
}

void ComputeMetrics(const PlanResult& plan, const RunRecord* rec, const Camera& planner_camera,
                    const Camera& true_camera, const RobotModel* robot, const ImageVec& desired_image_true_px,
                    RunSummary* out) {
  out->plan_status = plan.status;
  out->plan_time_ms = plan.plan_time_ms;
  out->n_poses = static_cast<long>(std::max(plan.poses_Y.size(), plan.image_px.size()));
  out->iterations = plan.iterations;
  if (!plan.image_px.empty()) {
    double m = std::numeric_limits<double>::infinity();
    for (const auto& s : plan.image_px) m = std::min(m, planner_camera.MinMarginPx(s));
    out->planned_min_margin_px = m;
  }
  if (robot != nullptr && !plan.joints.empty()) {
    double m = std::numeric_limits<double>::infinity();
    for (const auto& q : plan.joints) m = std::min(m, robot->MinJointMargin(q));
    out->planned_min_joint_margin = m;
  }
  // The same check of every plan (straight_line and the OMPL / NLopt paths included): plan_success in the
  // tables is plan_status success with plan_check ok.
  const bool has_images = !plan.image_px.empty(), has_joints = robot != nullptr && !plan.joints.empty();
  if (has_images && !(out->planned_min_margin_px >= -kPlanMarginTolerancePx)) {
    out->plan_check = PlanCheck::kLeavesImage;
  } else if (has_joints && !(out->planned_min_joint_margin >= -kPlanJointMarginTolerance)) {
    out->plan_check = PlanCheck::kJointLimit;
  } else {
    out->plan_check = has_images || has_joints ? PlanCheck::kOk : PlanCheck::kNone;
  }
  if (rec == nullptr || rec->t_s.empty()) return;
  out->sim_time_ms = rec->sim_time_ms;
  out->max_twist_error = rec->max_twist_error;
  double margin = std::numeric_limits<double>::infinity();
  for (const auto& s : rec->s_px) margin = std::min(margin, true_camera.MinMarginPx(s));
  out->tracked_min_margin_px = margin;
  if (robot != nullptr && !rec->q.empty()) {
    double m = std::numeric_limits<double>::infinity();
    for (const auto& q : rec->q) m = std::min(m, robot->MinJointMargin(q));
    out->tracked_min_joint_margin = m;
  }
  if (plan.control == ControlLaw::kTracking) {
    double mx = 0.0, sum2 = 0.0;
    long count = 0;
    for (size_t k = 0; k < rec->s_px.size(); ++k) {
      const ImageVec& s = rec->s_px[k];
      const ImageVec& r = rec->s_ref_px[k];
      for (int j = 0; j < s.size() / 2; ++j) {
        const double d = (s.segment<2>(2 * j) - r.segment<2>(2 * j)).norm();
        mx = std::max(mx, d);
        sum2 += d * d;
        ++count;
      }
    }
    out->max_tracking_error_px = mx;
    out->rms_tracking_error_px = std::sqrt(sum2 / std::max<long>(count, 1));
  }
  out->final_error_px = MaxPointDistance(rec->s_px.back(), desired_image_true_px);
  double dev = 0.0;
  const ImageVec& s0 = rec->s_px.front();
  for (const auto& s : rec->s_px) {
    for (int j = 0; j < s.size() / 2; ++j) {
      dev = std::max(dev, SegmentDistance(s.segment<2>(2 * j), s0.segment<2>(2 * j), desired_image_true_px.segment<2>(2 * j)));
    }
  }
  out->max_line_deviation_px = dev;
  double len = 0.0, rot = 0.0;
  for (size_t k = 1; k < rec->desired_T_camera.size(); ++k) {
    const Pose& a = rec->desired_T_camera[k - 1];
    const Pose& b = rec->desired_T_camera[k];
    len += (b.t - a.t).norm();
    rot += RotationToThetaU(a.R.transpose() * b.R).norm();
  }
  out->camera_path_length_m = len;
  out->camera_rotation_deg = rot * 180.0 / M_PI;
  const double chord = (rec->desired_T_camera.back().t - rec->desired_T_camera.front().t).norm();
  out->straightness = chord > 1e-9 ? len / chord : kNaN;
}

}  // namespace vsplan
