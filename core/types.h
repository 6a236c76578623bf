// Fixed-size and bounded Eigen types used in the hot loops (no heap allocation for up to kMaxPoints points).
#pragma once

#include <Eigen/Core>

namespace vsplan {

// Largest number of target points a planner step handles without touching the heap.
constexpr int kMaxPoints = 32;

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
// Image feature vector s = [u1 v1 ... un vn] (pixels), bounded size.
using ImageVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 2 * kMaxPoints, 1>;
// Per-point scalar (depths Z_j, ratios rho_j), bounded size.
using PointVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxPoints, 1>;
// Stacked interaction matrix, 2n x 6, bounded size.
using InteractionMat = Eigen::Matrix<double, Eigen::Dynamic, 6, 0, 2 * kMaxPoints, 6>;
// Stacked 3-D points, 3 x n, bounded size.
using Points3 = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxPoints>;

}  // namespace vsplan
