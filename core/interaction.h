// Interaction matrix of image points in pixel coordinates (method.md, "Interaction matrix"): ds/dt = L Tc.
#pragma once

#include <cstring>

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
  // l_u(1) = l_v(0) = 0: the same sums in the same order (bit for bit), without the products with those zeros,
  // each entry of the triangle read and written once for both rows, two entries per SSE2 operation (lanes are
  // independent: the same arithmetic as scalars). The 4 x 4 block of rows and columns 2-5 is updated as whole
  // rows: the three entries above its diagonal that this writes are never read.
  void AddPointNoSkew(const double (&lu)[6], double bu, const double (&lv)[6], double bv) {
    // Built from scalars (lu and lv were just written as scalars: a paired load of them would stall).
    const V2 lu23 = {lu[2], lu[3]}, lu45 = {lu[4], lu[5]}, lv23 = {lv[2], lv[3]}, lv45 = {lv[4], lv[5]};
    A_[0][0] += lu[0] * lu[0];
    A_[1][1] += lv[1] * lv[1];
    const V2 c01 = {lu[0], lv[1]};
    for (int i = 2; i < 6; ++i) {
      const V2 uv = {lu[i], lv[i]};
      Store(&A_[i][0], Load(&A_[i][0]) + uv * c01);  // (A_i0 + lu_i lu_0, A_i1 + lv_i lv_1)
      const V2 ui = {lu[i], lu[i]}, vi = {lv[i], lv[i]};
      Store(&A_[i][2], (Load(&A_[i][2]) + ui * lu23) + vi * lv23);
      if (i >= 4) Store(&A_[i][4], (Load(&A_[i][4]) + ui * lu45) + vi * lv45);
    }
    const V2 b01 = {bu, bv};
    Store(Ltb_, Load(Ltb_) + b01 * c01);
    const V2 bu2 = {bu, bu}, bv2 = {bv, bv};
    Store(Ltb_ + 2, (Load(Ltb_ + 2) + bu2 * lu23) + bv2 * lv23);
    Store(Ltb_ + 4, (Load(Ltb_ + 4) + bu2 * lu45) + bv2 * lv45);
  }
  // LDLT without pivoting (L^T L is symmetric positive semi-definite). False when the smallest pivot is not
  // above 1e-12 times the largest (a numerically rank-deficient L) or the solution is not finite.
  bool Solve(Vector6d* x) const;

 private:
  typedef double V2 __attribute__((vector_size(16)));  // GCC and clang vector extension
  static V2 Load(const double* p) {
    V2 v;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
  static void Store(double* p, V2 v) { std::memcpy(p, &v, sizeof v); }
  double A_[6][6] = {};  // lower triangle of L^T L
  double Ltb_[6] = {};
};

// Moore-Penrose pseudo-inverse of a 6 x 6 matrix by SVD (singular values below tol * max are dropped).
Matrix6d PseudoInverse6(const Matrix6d& A, double tol = 1e-10);

}  // namespace vsplan
