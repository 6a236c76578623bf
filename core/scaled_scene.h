// The image of a target's points at a scaled pose (Mezouar & Chaumette 2002, eq. 22-24): what the planners
// predict for an unknown target from the desired image, the plane normal n* and the per-point ratios
// d(M_j, Pi) / Z*_j (estimated by estimators/reconstruction.h). Part of the model, so planners need no
// estimator.
#pragma once

#include <Eigen/Core>
#include <string>

#include "core/camera.h"
#include "core/estimate_status.h"
#include "core/types.h"

namespace vsplan {

// What (22)-(24) need, computed once: the desired image in normalised coordinates and the per-point ratios.
struct ScaledScene {
  Camera cam;  // A (the estimated intrinsics)
  Eigen::Vector3d n_star = Eigen::Vector3d::UnitZ();
  Points3 m_desired;         // m*_j = A^{-1} p*_j, 3 x n
  PointVec ratios;           // d(M_j, Pi) / Z*_j (0 on Pi)
  PointVec inv_rho_desired;  // d* / Z*_j = n*^T m*_j - ratio_j (> 0)
};

// Checks sizes, finiteness and Z*_j > 0 (d* / Z*_j > 0). Allocation-free (bounded Eigen types).
EstimateStatus MakeScaledScene(const Camera& cam, const Eigen::Vector3d& n_star, const ImageVec& s_desired_px,
                               const PointVec& ratios, ScaledScene* scene, std::string* message = nullptr);

// s_k = image of the points at the scaled pose (R_k, t_dk) by (24), mu p_k = G_k p* + ratio A R_k^T t_dk, and
// optionally rho_k^j = Z_k^j / d*. Computed as A^{-1} times (24): Z_k/Z* m_k = R_k^T (m* - t_dk d*/Z*).
// kBehindCamera (s_k still filled, finite) when a point is at Z_k <= 0. No heap allocation.
EstimateStatus PredictImage(const ScaledScene& scene, const Eigen::Matrix3d& R_k, const Eigen::Vector3d& t_dk,
                            ImageVec* s_k_px, PointVec* rho_k = nullptr);

}  // namespace vsplan
