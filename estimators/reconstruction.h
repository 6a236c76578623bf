// Scaled Euclidean reconstruction from a plane homography (section IV, eq. 17-25): decomposition of H into
// (R_k, t_dk = t_k / d*, n*), the per-point ratios d(M_j, Pi) / Z*_j (eq. 25), the depth ratios
// rho_k^j = Z_k^j / d* (eq. 19) and the image of the points at any scaled pose (eq. 22-24).
//
// Convention: (R_k, t_k) is the pose of F_k in F* (X* = R_k X_k + t_k); Pi: n*^T X* = d* (d* > 0, n* unit);
// H = R_k^T - R_k^T t_dk n*^T (eq. 18). Signed distance d(M_j, Pi) = n*^T X*_j - d* (> 0 beyond Pi as seen
// from F*), the sign that makes (24) read mu p_k = G_k p* + (d(M_j, Pi) / Z*_j) A R_k^T t_dk.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/scaled_scene.h"
#include "core/types.h"
#include "core/estimate_status.h"
#include "estimators/homography.h"

namespace vsplan {

// ---- Decomposition of the Euclidean homography (cv::decomposeHomographyMat) ----

struct HomographyCandidate {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // R_k, pose rotation of F_k in F*
  Eigen::Vector3d t_d = Eigen::Vector3d::Zero();    // t_dk = t_k / d*, in F*
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();     // n*, unit, in F*
  bool in_front = false;                            // every point in front of F* and of F_k
  double transfer_rms_px = 0.0;                     // symmetric transfer RMS of A (R^T - R^T t_d n^T) A^{-1}
};

struct DecompositionOptions {
  // Tie-break between physically valid candidates: the largest n* . normal_prior. The default, the optical
  // axis of F*, picks the plane seen most frontally by the desired camera.
  Eigen::Vector3d normal_prior = Eigen::Vector3d::UnitZ();
  // Rule 4 (below): when no candidate passes rules 1-2, the constrained fit instead of kBehindCamera. The
  // closed loop's replans turn it off (a replan that fails keeps the current reference, which does better than a
  // fitted pose there: issue 26, docs/simulation.md).
  bool fit_in_front = true;
  // Rule 3 with a third image: the normals n* (in F*) of the candidates that pass rules 1-2 for another image of
  // the same plane against the same desired image. The true normal is common to the two pairs while each pair's
  // twin depends on its own displacement, so of two candidates that pass rules 1-2 the one nearest to one of these
  // is taken (decided_by_other_view) instead of the normal prior. Empty: the prior decides.
  std::vector<Eigen::Vector3d> consistent_with;
};

struct HomographyDecomposition {
  EstimateStatus status = EstimateStatus::kInvalidInput;
  std::string message;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // selected R_k
  Eigen::Vector3d t_d = Eigen::Vector3d::Zero();    // selected t_dk
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();     // selected n*
  bool ambiguous = false;  // two candidates passed rules 1-2: the normal prior decided (see below)
  bool decided_by_other_view = false;  // ambiguous, and opt.consistent_with decided instead of the prior
  int selected = -1;       // index in candidates
  int num_candidates = 0;  // as returned by OpenCV (1, 2 or 4)
  bool fitted = false;     // rule 4: no candidate was in front; (R, t_d, n) is the constrained fit (selected -1)
  double fitted_rms_px = 0.0;  // its pixel RMS in the current image
  std::array<HomographyCandidate, 4> candidates;
};

// Selection rule among the (up to 4) candidates of cv::decomposeHomographyMat (G: p_k ~ G p*, any scale or
// sign, normalised by NormaliseHomography; s_*: images of >= 3 points of Pi only, they give m* and m_k):
//  1. keep the candidates for which every point j is in front of both cameras:
//     F*: Z*_j = d* / (n*^T m*_j) > 0, i.e. n*^T m*_j > 0;
//     F_k: Z_k^j = d* (1 - n*^T t_dk) / (n*^T R_k m_k^j) > 0 (eq. 19 on Pi), i.e. (1 - n*^T t_dk) n*^T R_k m_k^j > 0;
//  2. of those, keep the ones whose normal faces the desired camera, n*_z > 0 (Pi seen from the front by F*);
//  3. one left: it. None left: kBehindCamera. Two left (the twofold ambiguity of a planar scene): both
//     reproduce G exactly, so their transfer errors agree to round-off and cannot separate them; take the
//     largest n* . opt.normal_prior and set ambiguous = true. The twin of (R, t_d, n*) has the normal
//     +-(t_d - |t_d|^2 n* / 2) normalised (H^T H = I - n* a^T - a n*^T, a = t_d - |t_d|^2 n* / 2, has exactly
//     two factorisations), so the default prior (optical axis of F*) is right iff
//     n*_z > |z-component of that unit vector|: it fails only for displacements close to the normal of Pi.
//     Tested in tests/estimators_test.cc (Homography.TwinNormalAndWhenTheDefaultPriorPicksTheTruth). Nothing
//     else in the two images separates the twins (both cameras on the same side of Pi is det H > 0, common to
//     all candidates): over 2000 seeded planar cases of unknown_calibrated's ranges, 1896 are ambiguous and the
//     prior picks the twin in 84 (Homography.DecompositionBranchOverSeededPlanarCases, issue 26).
//  4. None left (opt.fit_in_front): with wrong intrinsics A-hat^{-1} G A-hat is no Euclidean homography of the
//     scene and every exact factorisation can put a point behind a camera (9 of 300 planar cases of
//     unknown_uncalibrated, seed 101). Then (R, t_d, n*) minimising the pixel error of (22)-(24) in the current
//     image with every point in front of both cameras and n*_z > 0 (Ceres from each candidate, from each with n* = z
//     and t_d = 0, and from the identity), fitted = true, selected = -1; kBehindCamera only when no start is
//     feasible. Never used with the true camera and exact images (the truth passes rules 1-2).
bool DecomposeHomography(const Camera& cam, const Eigen::Matrix3d& G, const ImageVec& s_current_px,
                         const ImageVec& s_desired_px, const DecompositionOptions& opt, HomographyDecomposition* out);
bool DecomposeHomography(const Camera& cam, const Eigen::Matrix3d& G, const ImageVec& s_current_px,
                         const ImageVec& s_desired_px, HomographyDecomposition* out);

// G_k = A (R_k^T - R_k^T t_dk n*^T) A^{-1} (eq. 22).
Eigen::Matrix3d HomographyFromScaledPose(const Camera& cam, const Eigen::Matrix3d& R_k, const Eigen::Vector3d& t_dk,
                                         const Eigen::Vector3d& n_star);

// ---- Per-point ratios ----

// ratios_j = d(M_j, Pi) / Z*_j from the initial and desired images (eq. 25), with G_i built from (R_i, t_di, n*)
// by (22) so that its scale is that of (24). Magnitude ||G_i p* x p_i|| / ||A R_i^T t_di x p_i||; sign from
// (24) crossed with p_i: G_i p* x p_i = -ratio (A R_i^T t_di x p_i), taken from the dot product of the two
// cross products (the paper's "first components", without the failure when a first component vanishes).
// ~0 for the points of Pi. kRankDeficient when A R_i^T t_di x p_i ~ 0 (no translation, or p_i at the epipole).
EstimateStatus PlaneDistanceRatios(const Camera& cam, const Eigen::Matrix3d& R_i, const Eigen::Vector3d& t_di,
                                   const Eigen::Vector3d& n_star, const ImageVec& s_initial_px,
                                   const ImageVec& s_desired_px, PointVec* ratios, std::string* message = nullptr);

// rho_k^j = Z_k^j / d* for points of Pi (eq. 19, first form): rho = (1 - n*^T t_dk) / (n*^T R_k m_k).
// (method.md writes n*^T R_k^T t_dk in the numerator; with t_dk expressed in F*, as here, it is n*^T t_dk.)
// kBehindCamera when a rho is <= 0, kRankDeficient when n*^T R_k m_k ~ 0.
EstimateStatus DepthRatiosOnPlane(const Camera& cam, const Eigen::Matrix3d& R_k, const Eigen::Vector3d& t_dk,
                                  const Eigen::Vector3d& n_star, const ImageVec& s_k_px, PointVec* rho,
                                  std::string* message = nullptr);

// rho_k^j = Z_k^j / d* for any point (eq. 19, second form; needs a translation):
// rho = sigma ||R_k^T t_dk|| / ||sigma m_k - R_k^T m*||, sigma = ||[R_k^T t_dk]x R_k^T m*|| / ||[R_k^T t_dk]x m_k||.
// kRankDeficient when t_dk ~ 0 or a point is at the epipole.
EstimateStatus DepthRatiosOffPlane(const Camera& cam, const Eigen::Matrix3d& R_k, const Eigen::Vector3d& t_dk,
                                   const ImageVec& s_k_px, const ImageVec& s_desired_px, PointVec* rho,
                                   std::string* message = nullptr);

// ---- Image of the points at a scaled pose (eq. 22-24): ScaledScene, MakeScaledScene, PredictImage are in
// core/scaled_scene.h (the model the planners use) ----

// ---- Non-planar target: one consistent scaled reconstruction (issue 16) ----
//
// The route "plane homography from F, then DecomposeHomography" decomposes A-hat^{-1} G A-hat on its own: with
// wrong intrinsics A-hat R^T t_d is then not the epipole of F, and (24) predicts the off-plane points from two
// inconsistent quantities (12.6 px off the measured initial image at t = 0 on unknown_nonplanar_bad). Here:
//  1. linear, consistent by construction: F and the plane homography G = [e']x F + e' v^T of the 3 plane points
//     (EstimatePlaneHomographyFromFundamental), then the decomposition constrained to the measured epipole:
//     R_i^T t_di = c e-hat with e-hat = A-hat^{-1} e' (so A-hat R_i^T t_di ~ e' exactly), R_i^T the rotation
//     nearest A-hat^{-1} G A-hat on the plane orthogonal to e-hat (Procrustes: the family G + e' v^T changes
//     only the e-hat component), c n* from the 3 plane points by (24), each other point's d*/Z*_j by least squares
//     on (24) crossed with m_i (a point that would be behind a camera takes the in-front d*/Z* of smallest pixel
//     error on a log grid); of the twisted pair (both signs of A-hat^{-1} G A-hat) the one with the fewest such
//     points, then the smaller reprojection error; when neither has the plane points in front of both cameras
//     (with noise F's epipole can be far off), the best of the starts of step 2 below instead of a refusal;
//  2. refined (opt.refine) by Ceres, from several starts (NonPlanarOptions::other_start_gain_px): a bundle
//     adjustment of the scaled structure with A-hat held fixed, over (R_i, t_di, n* unit, d*/Z*_j of the
//     off-plane points), the plane points kept on Pi (d*/Z* = n*^T m*, the gauge d* = 1), each desired ray kept
//     on its measurement m*_j (so the plan still ends exactly at the measured s*: the desired-image residual is 0
//     by construction), minimising the pixel reprojection error of (24) in the initial image, i.e. exactly what
//     PredictImage gives the planner at (R_i, t_di). Never worse than step 1.
// With the true intrinsics and no noise both steps reproduce the truth. With wrong intrinsics no Euclidean
// structure seen by A-hat reproduces both images exactly in general (A-hat^T F A-hat is not an essential matrix:
// two constraints), so a residual remains; it is what reprojection_*_refined report.
struct NonPlanarOptions {
  bool refine = true;        // run the bundle adjustment after the linear step
  int max_iterations = 200;  // Ceres (Levenberg-Marquardt) iterations
  // Step 2 runs from the two constrained candidates, from the in-front candidates of the unconstrained
  // decomposition of G and from the pose of the essential matrix of all the points (8-point projected, 5-point
  // RANSAC; Pi through the 3 triangulated plane points); one of the others replaces the constrained result only
  // when its RMS is lower by more than this (px): with a short baseline and wrong intrinsics the wrong twin of the
  // structure can fit slightly better (measured 0.29 against 0.15 px on a generated case whose closed loop then
  // fails; at 0 the closed loop loses 19 of 500 unknown_calibrated successes, docs/simulation.md, issue 26).
  double other_start_gain_px = 0.5;
  HomographyOptions route;  // the fundamental-matrix route of step 1 (its own refinement on or off)
  bool IsValid(std::string* error) const;
};

struct NonPlanarReconstruction {
  EstimateStatus status = EstimateStatus::kInvalidInput;
  std::string message;  // empty on kOk
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // R_i
  Eigen::Vector3d t_d = Eigen::Vector3d::Zero();    // t_di = t_i / d*, in F*
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();     // n*, unit
  PointVec ratios;                                  // d(M_j, Pi) / Z*_j, 0 for the 3 plane points
  Eigen::Matrix3d F = Eigen::Matrix3d::Zero();      // the measured fundamental matrix (p_i^T F p* = 0), ||F|| = 1
  Eigen::Vector3d epipole_measured = Eigen::Vector3d::Zero();  // e' (F^T e' = 0), unit, pixel homogeneous
  // Reprojection of (24) at (R_i, t_di) against the measured initial image, px (desired image: 0 by construction).
  double reprojection_rms_px_linear = 0.0;
  double reprojection_max_px_linear = 0.0;
  double reprojection_rms_px_refined = 0.0;  // = linear when refine is false
  double reprojection_max_px_refined = 0.0;
  int iterations = 0;
};

bool ReconstructNonPlanar(const Camera& cam, const ImageVec& s_initial_px, const ImageVec& s_desired_px,
                          const std::array<int, 3>& plane_points, const NonPlanarOptions& opt,
                          NonPlanarReconstruction* out);

// Step 2 alone, from a given structure (R_i, t_di, n*, ratios; the ratios of the plane points are set to 0); F
// and the epipole are not computed (left 0); the *_linear figures are those of the given structure. Checks:
// n >= 8, finite input, a rotation, distinct plane indices, every point in front of both cameras.
bool RefineNonPlanar(const Camera& cam, const ImageVec& s_initial_px, const ImageVec& s_desired_px,
                     const std::array<int, 3>& plane_points, const NonPlanarOptions& opt,
                     const Eigen::Matrix3d& R_init, const Eigen::Vector3d& t_d_init, const Eigen::Vector3d& n_init,
                     const PointVec& ratios_init, NonPlanarReconstruction* out);

// The epipole A R_k^T t_dk (homogeneous pixels, unnormalised) that (24) predicts with at a scaled pose; with
// G_k of (22) it gives the model's fundamental matrix [A R_k^T t_dk]x G_k.
Eigen::Vector3d EpipoleFromScaledPose(const Camera& cam, const Eigen::Matrix3d& R_k, const Eigen::Vector3d& t_dk);

// Reprojection of (22)-(24) at (R_k, t_dk) against s_k_px (what PredictImage gives a planner): RMS and max over the
// points of the 2-D error, px. kBehindCamera / kInvalidInput as MakeScaledScene and PredictImage.
EstimateStatus ScaledReprojectionErrorPx(const Camera& cam, const Eigen::Vector3d& n_star, const PointVec& ratios,
                                         const Eigen::Matrix3d& R_k, const Eigen::Vector3d& t_dk,
                                         const ImageVec& s_k_px, const ImageVec& s_desired_px, double* rms_px,
                                         double* max_px);

}  // namespace vsplan
