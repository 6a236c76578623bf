// The metrics of one run (docs/metrics.md): the names are the summary.json keys and the CSV columns.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/planner.h"
#include "core/sim.h"

namespace vsplan {

struct RunSummary {
  std::string scenario;
  std::string planner;
  std::string options;
  Status status = Status::kInvalidInput;
  Status plan_status = Status::kInvalidInput;
  std::string message;
  // NaN where a metric does not apply (no robot, no reference, no simulation); written as null / empty.
  double planned_min_margin_px;
  double tracked_min_margin_px;
  double planned_min_joint_margin;
  double tracked_min_joint_margin;
  double max_tracking_error_px;
  double rms_tracking_error_px;
  double final_error_px;
  double max_line_deviation_px;  // max distance of a tracked point to its straight initial-desired image segment
  double camera_path_length_m;
  double camera_rotation_deg;
  double straightness;
  double max_twist_error;  // max ||commanded - realised camera twist|| (limits, saturation, hand-eye error)
  double plan_time_ms;
  double sim_time_ms;
  long n_poses = 0;
  long iterations = 0;
  // Keys of the scenario that the run did not use: "planner.options.KEY" for a planner option the file gave
  // for another planner than the one run (--planner, a suite's planner list). summary.json: `unused_keys`.
  std::vector<std::string> unused_keys;

  RunSummary();
  // (name, value) in the documented order, numbers formatted with 10 significant digits, NaN as "".
  std::vector<std::pair<std::string, std::string>> Columns() const;
};

// Fills the metrics from the plan and (when simulated) the record. desired_image_true_px is the image of
// the target through the true camera at the desired pose: final_error_px is measured against it.
void ComputeMetrics(const PlanResult& plan, const RunRecord* record, const Camera& planner_camera,
                    const Camera& true_camera, const RobotModel* robot, const ImageVec& desired_image_true_px,
                    RunSummary* out);

}  // namespace vsplan
