// Plane homographies between the desired image and the current (or initial) image (section IV, eq. 15-18).
//
// Pixel (projective) homography G: p_k ~ G p* for the points of the plane Pi (homogeneous pixels p = [u v 1]).
// Euclidean homography H = A^{-1} G A = R_k^T - R_k^T t_dk n*^T (eq. 17-18, checked numerically in
// tests/estimators_test.cc), where (R_k, t_k) is the pose of F_k in F* (X* = R_k X_k + t_k), t_dk = t_k / d*
// and n*^T X* = d* on Pi. Then Z_k m_k = Z* H m* for the points of Pi.
//
// Two estimators: from >= 4 coplanar matches (OpenCV linear + Ceres symmetric transfer error), and, for a
// non-planar target, from the fundamental matrix and 3 points defining Pi (>= 8 points in all).
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

#include "core/camera.h"
#include "core/types.h"
#include "core/estimate_status.h"

namespace vsplan {

struct HomographyOptions {
  bool refine = true;           // run the Ceres refinement after the linear step
  int max_iterations = 200;     // Ceres (Levenberg-Marquardt) iterations
  double collinear_tol = 1e-8;  // second / first singular value of the centred image points below this: collinear
  double rank_tol = 1e-10;      // singular values of the (normalised) linear system below rank_tol * largest: zero
};

struct HomographyEstimate {
  EstimateStatus status = EstimateStatus::kInvalidInput;
  std::string message;  // empty on kOk
  // p_k ~ G p*, scaled so that G = A H A^{-1} exactly (identity on failure).
  Eigen::Matrix3d G = Eigen::Matrix3d::Identity();
  // H = A^{-1} G A, middle singular value 1, sign such that Z_k / Z* = (H m*)_z > 0 for every point.
  Eigen::Matrix3d H = Eigen::Matrix3d::Identity();
  double transfer_rms_px_linear = 0.0;   // symmetric transfer RMS (SymmetricTransferRmsPx) of the linear step
  double transfer_rms_px_refined = 0.0;  // the same after the refinement (= linear when refine is false)
  int iterations = 0;                    // Ceres iterations
};

// From >= 4 matches of coplanar points: cv::findHomography(desired, current, method 0) (normalised DLT; with
// n > 4 OpenCV also polishes the one-sided transfer error), then Ceres on the symmetric transfer error with
// ||G_n||_F = 1 (SphereManifold<9>, G_n in Hartley-normalised coordinates). Checks: n >= 4, finite input,
// neither image collinear, >= 4 distinct points, rank 8 of the DLT system (no 3 collinear of 4), every point
// in front of both cameras (a common sign of (H m*)_z).
bool EstimateHomography(const Camera& cam, const ImageVec& s_current_px, const ImageVec& s_desired_px,
                        const HomographyOptions& opt, HomographyEstimate* out);

// The Ceres refinement alone, from G_init (any scale; same checks).
bool RefineHomography(const Camera& cam, const ImageVec& s_current_px, const ImageVec& s_desired_px,
                      const HomographyOptions& opt, const Eigen::Matrix3d& G_init, HomographyEstimate* out);

// sqrt( sum_j (||p_k^j - pi(G p*^j)||^2 + ||p*^j - pi(G^{-1} p_k^j)||^2) / (2 n) ), px: the RMS of the 2-D
// transfer error over both directions. Infinite when a point maps to infinity.
double SymmetricTransferRmsPx(const Eigen::Matrix3d& G, const ImageVec& s_current_px, const ImageVec& s_desired_px);

// Scales G (any scale and sign) to the Euclidean form: H = A^{-1} G A / sigma_2, sign with (H m*_j)_z > 0 for
// every j, and G = A H A^{-1}. kBehindCamera when the signs disagree (a point behind one camera), kRankDeficient
// when G is singular or not finite.
EstimateStatus NormaliseHomography(const Camera& cam, const Eigen::Matrix3d& G_any, const ImageVec& s_desired_px,
                                   Eigen::Matrix3d* G, Eigen::Matrix3d* H, std::string* message = nullptr);

// ---- Non-planar target: the plane through 3 chosen points, from the fundamental matrix ----

struct FundamentalHomographyEstimate {
  EstimateStatus status = EstimateStatus::kInvalidInput;
  std::string message;
  Eigen::Matrix3d G = Eigen::Matrix3d::Identity();            // as HomographyEstimate::G, for the plane of the 3 points
  Eigen::Matrix3d H = Eigen::Matrix3d::Identity();            // as HomographyEstimate::H
  Eigen::Matrix3d F = Eigen::Matrix3d::Zero();                // p_k^T F p* = 0, ||F||_F = 1; F = [e']x G
  Eigen::Vector3d epipole_current = Eigen::Vector3d::Zero();  // e' (F^T e' = 0), unit norm, pixel homogeneous
  double transfer_rms_px_linear = 0.0;                        // symmetric transfer RMS of G over the 3 plane points
  double transfer_rms_px_refined = 0.0;
  double epipolar_rms_px_linear = 0.0;  // RMS Sampson distance of F = [e']x G over all points, px
  double epipolar_rms_px_refined = 0.0;
  double cost_linear = 0.0;  // sum of the squared residuals the refinement minimises (px^2), both terms
  double cost_refined = 0.0;
  int iterations = 0;
};

// s_current_px / s_desired_px: n >= 8 matches (the 3 points of plane_points, distinct indices, plus >= 5 others).
// Linear: F by cv::findFundamentalMat(FM_8POINT), e' its left null vector, then the plane homography compatible
// with F (Hartley-Zisserman, result 13.6): G = [e']x F + e' v^T with v from p_i x G p*_i = 0 at the 3 plane
// points. Refinement (opt.refine): Ceres over (G, e') with ||G_n||_F = ||e'_n|| = 1 (10 DOF = F (7) + plane (3))
// of the symmetric transfer error of the 3 plane points plus the Sampson epipolar distance of all n points,
// F = [e']x G, both in px. Checks: n >= 8, finite input, plane points not collinear in either image, rank 8 of
// the 8-point system (not all points coplanar, no duplicates), plane points in front of both cameras.
bool EstimatePlaneHomographyFromFundamental(const Camera& cam, const ImageVec& s_current_px,
                                            const ImageVec& s_desired_px, const std::array<int, 3>& plane_points,
                                            const HomographyOptions& opt, FundamentalHomographyEstimate* out);

// The refinement alone, from a plane homography G_init and the current-image epipole e_init (any scales).
bool RefinePlaneHomographyFromFundamental(const Camera& cam, const ImageVec& s_current_px, const ImageVec& s_desired_px,
                                          const std::array<int, 3>& plane_points, const HomographyOptions& opt,
                                          const Eigen::Matrix3d& G_init, const Eigen::Vector3d& e_init,
                                          FundamentalHomographyEstimate* out);

}  // namespace vsplan
