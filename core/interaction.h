// Interaction matrix of image points in pixel coordinates (method.md, "Interaction matrix"): ds/dt = L Tc.
#pragma once

#include <Eigen/Core>

#include "core/camera.h"
#include "core/types.h"

namespace vsplan {

// 2 x 6 interaction matrix of one point with normalised coordinates (x, y) and depth Z (metres):
// L = a * [[-1/Z, 0, x/Z, x y, -(1 + x^2), y], [0, -1/Z, y/Z, 1 + y^2, -x y, -x]], a = [[a_u, a_uv], [0, a_v]].
// (Inline: it is evaluated per point in the planner's inner loop.)
inline Eigen::Matrix<double, 2, 6> PointInteraction(const Camera& cam, double x, double y, double Z) {
  const double iz = 1.0 / Z;
  // Rows of the interaction of the normalised point (x, y); L = a * Lm with a upper triangular, written out.
  Eigen::Matrix<double, 1, 6> l0, l1;
  l0 << -iz, 0.0, x * iz, x * y, -(1.0 + x * x), y;
  l1 << 0.0, -iz, y * iz, 1.0 + y * y, -x * y, -x;
  Eigen::Matrix<double, 2, 6> L;
  L.row(0) = cam.au * l0 + cam.auv * l1;
  L.row(1) = cam.av * l1;
  return L;
}

// Stacked 2n x 6 interaction matrix of the pixel points s = [u1 v1 ...] with depths Z, using cam to go from
// pixels to normalised coordinates (so the estimated camera gives L-hat).
void StackedInteraction(const Camera& cam, const ImageVec& s, const PointVec& Z, InteractionMat* L);

// x = L^+ b, the minimum-norm least-squares solution (the Moore-Penrose pseudo-inverse exists for every L), with
// singular values of L at or below kPseudoInverseRelTol times the largest taken as zero (ViSP's threshold).
// Fast path: the 6 x 6 normal equations L^T L x = L^T b by LDLT when they are well conditioned (smallest pivot
// above kNormalEquationsMinPivotRatio times the largest, i.e. cond(L) below about 1e4, so that the cond(L)^2 eps
// they lose stays below 1e-8). Otherwise (rank-deficient L, e.g. the mean interaction matrix at exactly 90 deg
// about the optical axis, rank 4; or ill-conditioned): a Householder QR of L, then the SVD of its 6 x 6
// triangle R (the singular values of L). No heap allocation on either path. Returns false only when L is zero
// or not finite, or the solution is not finite.
constexpr double kPseudoInverseRelTol = 1e-6;
constexpr double kNormalEquationsMinPivotRatio = 1e-8;
bool PseudoInverseSolve(const InteractionMat& L, const ImageVec& b, Vector6d* x);
// The rank-revealing path of PseudoInverseSolve alone (QR, then the SVD of R; same threshold): for tests.
bool RankRevealingSolve(const InteractionMat& L, const ImageVec& b, Vector6d* x);

// The 6 x 6 normal equations L^T L x = L^T b of a least-squares problem, accumulated one row of L at a time
// (so L need not be stored), only the lower triangle of L^T L. Solve() is a square-root-free Cholesky (LDLT)
// of that triangle with PseudoInverseSolve's kind of rank test on its pivots (the same result up to rounding).
class NormalEquations {
 public:
  using Row = Eigen::Matrix<double, 1, 6>;
  void Add(const Row& l, double b) {
    for (int i = 0; i < 6; ++i) {
      for (int j = 0; j <= i; ++j) A_[i][j] += l(i) * l(j);
      Ltb_[i] += b * l(i);
    }
  }
  // Add(l_u, b_u) then Add(l_v, b_v) of one image point seen by a camera without skew (a_uv = 0), whose rows have
  // l_u(1) = l_v(0) = 0: the same sums in the same order (bit for bit), without the products with those zeros and
  // with each entry of the triangle read and written once for both rows.
  void AddPointNoSkew(const double (&lu)[6], double bu, const double (&lv)[6], double bv) {
    A_[0][0] += lu[0] * lu[0];
    A_[1][1] += lv[1] * lv[1];
    for (int i = 2; i < 6; ++i) {
      A_[i][0] += lu[i] * lu[0];
      A_[i][1] += lv[i] * lv[1];
      for (int j = 2; j <= i; ++j) A_[i][j] = (A_[i][j] + lu[i] * lu[j]) + lv[i] * lv[j];
    }
    Ltb_[0] += bu * lu[0];
    Ltb_[1] += bv * lv[1];
    for (int i = 2; i < 6; ++i) Ltb_[i] = (Ltb_[i] + bu * lu[i]) + bv * lv[i];
  }
  // LDLT without pivoting (L^T L is symmetric positive semi-definite). False when the smallest pivot is not
  // above 1e-12 times the largest (a numerically rank-deficient L) or the solution is not finite.
  bool Solve(Vector6d* x) const;

 private:
  double A_[6][6] = {};  // lower triangle of L^T L
  double Ltb_[6] = {};
};

// Moore-Penrose pseudo-inverse of a 6 x 6 matrix by SVD (singular values below tol * max are dropped).
Matrix6d PseudoInverse6(const Matrix6d& A, double tol = 1e-10);

}  // namespace vsplan
