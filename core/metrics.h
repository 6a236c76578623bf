// The metrics of one run (docs/metrics.md): the names are the summary.json keys and the CSV columns.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/planner.h"
#include "core/sim.h"

namespace vsplan {

// One check of every planner's plan, whatever the planner (docs/metrics.md, `plan_check`): the planned images
// inside the estimated camera's image and the planned joints inside their limits, within one tolerance.
constexpr double kPlanMarginTolerancePx = 1e-2;   // a planned point may be this far outside and still count
constexpr double kPlanJointMarginTolerance = 1e-6;  // the same, as a fraction of a joint's range
enum class PlanCheck {
  kOk,           // every planned image inside, every planned joint inside its range
  kLeavesImage,  // a planned point is outside the image by more than kPlanMarginTolerancePx
  kJointLimit,   // a planned joint is beyond a limit by more than kPlanJointMarginTolerance
  kNone,         // nothing to check: the plan has neither images nor joints (ibvs_classic, pbvs, a refusal)
};
const char* ToString(PlanCheck c);

// The certificate of the continuous reference (core/certificate.h, docs/metrics.md `reference_check`): the
// splines s*(t) and q(t) between the samples, with the same tolerances as plan_check.
enum class ReferenceCheck {
  kOk,           // s*(t) inside the image and q(t) inside the joint ranges for every t, within the tolerances
  kLeavesImage,  // the spline s*(t) leaves the image by more than kPlanMarginTolerancePx somewhere
  kJointLimit,   // the joint spline q(t) passes a limit by more than kPlanJointMarginTolerance somewhere
  kNone,         // no reference (not the tracking law, or the plan was not used)
};
const char* ToString(ReferenceCheck c);

struct RunSummary {
  std::string scenario;
  std::string planner;
  std::string options;
  Status status = Status::kInvalidInput;
  Status plan_status = Status::kInvalidInput;
  PlanCheck plan_check = PlanCheck::kNone;
  ReferenceCheck reference_check = ReferenceCheck::kNone;
  std::string message;
  // NaN where a metric does not apply (no robot, no reference, no simulation); written as null / empty.
  double planned_min_margin_px;
  double tracked_min_margin_px;
  double planned_min_joint_margin;
  double tracked_min_joint_margin;
  double reference_min_margin_px;     // exact min image margin of the spline s*(t) (estimated camera)
  double reference_min_joint_margin;  // exact min joint margin of the joint spline q(t)
  double reference_duration_s;        // time the timing law takes to traverse the reference (core/timing.h)
  double max_tracking_error_px;
  double rms_tracking_error_px;
  double final_error_px;
  double max_line_deviation_px;  // max distance of a tracked point to its straight initial-desired image segment
  double camera_path_length_m;
  double camera_rotation_deg;
  double straightness;
  double max_twist_error;  // max ||commanded - realised camera twist|| (limits, saturation, hand-eye error)
  double plan_time_ms;  // wall time around Solve, measured by the harness (pipeline/run.cc)
  double plan_cpu_ms;   // CPU time of the planning thread around Solve
  double sim_time_ms;   // wall time around Simulate
  double sim_cpu_ms;    // CPU time around Simulate
  int over_budget = 0;  // 1: plan_cpu_ms > 1000 planner.max_time_s + max(10 ms, 5 %)
  long n_poses = 0;
  long iterations = 0;
  // Keys of the scenario that the run did not use: "planner.options.KEY" for a planner option the file gave
  // for another planner than the one run (--planner, a suite's planner list). summary.json: `unused_keys`.
  std::vector<std::string> unused_keys;

  RunSummary();
  // (name, value) in the documented order, numbers formatted with 10 significant digits, NaN as "".
  std::vector<std::pair<std::string, std::string>> Columns() const;
};

// What a metric column means to a table (docs/metrics.md): its unit, whether more is better, and its kind.
enum class Direction { kLowerIsBetter, kHigherIsBetter, kNeither };
struct MetricSpec {
  const char* name;     // the column / summary.json key
  const char* unit;     // "px", "m", "ms", "-" ...
  Direction direction;  // how the tables read it ("higher is better" is said in their headers)
  const char* kind;     // "status", "quality" (outcome of the run), "cost" (time, size of the work)
};
// Every column of RunSummary::Columns(), in that order.
const std::vector<MetricSpec>& MetricSpecs();
// The spec of `name`; nullptr for an unknown name.
const MetricSpec* FindMetricSpec(const std::string& name);

// Fills the metrics from the plan and (when simulated) the record. desired_image_true_px is the image of
// the target through the true camera at the desired pose: final_error_px is measured against it.
void ComputeMetrics(const PlanResult& plan, const RunRecord* record, const Camera& planner_camera,
                    const Camera& true_camera, const RobotModel* robot, const ImageVec& desired_image_true_px,
                    RunSummary* out);

}  // namespace vsplan
