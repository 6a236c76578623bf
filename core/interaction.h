// Interaction matrix of image points in pixel coordinates (method.md, "Interaction matrix"): ds/dt = L Tc.
#pragma once

#include <Eigen/Core>

#include "core/camera.h"
#include "core/types.h"

namespace vsplan {

// 2 x 6 interaction matrix of one point with normalised coordinates (x, y) and depth Z (metres):
// L = a * [[-1/Z, 0, x/Z, x y, -(1 + x^2), y], [0, -1/Z, y/Z, 1 + y^2, -x y, -x]], a = [[a_u, a_uv], [0, a_v]].
Eigen::Matrix<double, 2, 6> PointInteraction(const Camera& cam, double x, double y, double Z);

// Stacked 2n x 6 interaction matrix of the pixel points s = [u1 v1 ...] with depths Z, using cam to go from
// pixels to normalised coordinates (so the estimated camera gives L-hat).
void StackedInteraction(const Camera& cam, const ImageVec& s, const PointVec& Z, InteractionMat* L);

// Least-squares solve L^+ b for a full-column-rank L (2n >= 6), through the 6 x 6 normal equations: no heap.
// Returns false when L^T L is numerically singular.
bool PseudoInverseSolve(const InteractionMat& L, const ImageVec& b, Vector6d* x);

// Moore-Penrose pseudo-inverse of a 6 x 6 matrix by SVD (singular values below tol * max are dropped).
Matrix6d PseudoInverse6(const Matrix6d& A, double tol = 1e-10);

}  // namespace vsplan
