// Internal to estimators/: the Ceres settings and the solve-and-accept step shared by the refinements (pose,
// homography, plane homography from the fundamental matrix). Included only by estimators/*.cc.
#pragma once

#include <exception>
#include <string>

#include <ceres/ceres.h>

#include "core/estimate_status.h"

namespace vsplan {
namespace estimators_internal {

// Dense QR Levenberg-Marquardt, silent, one thread, tight tolerances.
inline ceres::Solver::Options SolverOptions(int max_iterations) {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.max_num_iterations = max_iterations;
  so.function_tolerance = 1e-10;
  so.gradient_tolerance = 1e-12;
  so.parameter_tolerance = 1e-12;
  so.num_threads = 1;
  return so;
}

// Builds a Ceres problem with build(&problem), solves it, records the iterations in out, and calls
// accept(improved) when the solution is usable (improved: the cost did not increase; LM never increases it,
// the test guards round-off). An unusable solution, the iteration limit or an exception from Ceres is
// kNotConverged with Ceres' words, and false.
template <class Out, class Build, class Accept>
bool SolveRefinement(int max_iterations, Out* out, Build&& build, Accept&& accept) {
  try {
    ceres::Problem problem;
    build(&problem);
    ceres::Solver::Summary summary;
    ceres::Solve(SolverOptions(max_iterations), &problem, &summary);
    out->iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
    if (!summary.IsSolutionUsable()) {
      out->status = EstimateStatus::kNotConverged;
      out->message = "Ceres: " + summary.BriefReport();
      return false;
    }
    accept(summary.final_cost <= summary.initial_cost);
    if (summary.termination_type == ceres::NO_CONVERGENCE) {
      out->status = EstimateStatus::kNotConverged;
      out->message = "Ceres: iteration limit reached (" + std::to_string(out->iterations) + ")";
      return false;
    }
    return true;
  } catch (const std::exception& e) {
    out->status = EstimateStatus::kNotConverged;
    out->message = std::string("Ceres threw: ") + e.what();
  } catch (...) {
    out->status = EstimateStatus::kNotConverged;
    out->message = "Ceres threw an unknown exception";
  }
  return false;
}

}  // namespace estimators_internal
}  // namespace vsplan
