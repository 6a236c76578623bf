// The estimators as a module (issue 13): libvsplan_estimators.so holds the estimators and, with them, OpenCV and
// Ceres, which cost ~12 ms of dynamic loading and relocation at the start of every process that links them.
// The run pipeline reaches the functions it needs through this table, loaded (core/plugin.h: LoadModule) by
// the first scenario that needs an estimate (planner.poses: from_images, or an unknown target); a process that
// plans a known target from known poses never loads them. Tests and benchmarks of the estimators themselves
// link the static vsplan_estimators and call the functions directly.
#pragma once

#include <array>
#include <string>

#include "estimators/homography.h"
#include "estimators/pose.h"
#include "estimators/reconstruction.h"

namespace vsplan {

// Changes whenever a signature below or a structure they take changes.
constexpr int kEstimatorsApiVersion = 2;
constexpr const char* kEstimatorsModule = "estimators";               // libvsplan_estimators.so
constexpr const char* kEstimatorsEntryPoint = "vsplan_estimators_api";

struct EstimatorsApi {
  bool (*estimate_pose)(const Camera& cam, const Points3& X_o, const ImageVec& s_px, const PoseOptions& opt,
                        PoseEstimate* out);
  bool (*estimate_homography)(const Camera& cam, const ImageVec& s_current_px, const ImageVec& s_desired_px,
                              const HomographyOptions& opt, HomographyEstimate* out);
  bool (*decompose_homography)(const Camera& cam, const Eigen::Matrix3d& G, const ImageVec& s_current_px,
                               const ImageVec& s_desired_px, const DecompositionOptions& opt,
                               HomographyDecomposition* out);
  EstimateStatus (*plane_distance_ratios)(const Camera& cam, const Eigen::Matrix3d& R_i, const Eigen::Vector3d& t_di,
                                          const Eigen::Vector3d& n_star, const ImageVec& s_initial_px,
                                          const ImageVec& s_desired_px, PointVec* ratios, std::string* message);
  bool (*reconstruct_non_planar)(const Camera& cam, const ImageVec& s_initial_px, const ImageVec& s_desired_px,
                                 const std::array<int, 3>& plane_points, const NonPlanarOptions& opt,
                                 NonPlanarReconstruction* out);
};

// The module's entry point: its table, or nullptr for another kEstimatorsApiVersion.
using EstimatorsEntry = const EstimatorsApi* (*)(int api_version);

}  // namespace vsplan
