#include "core/joint_path.h"

#include <cmath>
#include <utility>

// GCC only (clang has no optimize attribute, and vectorises this loop differently).
#if defined(__GNUC__) && !defined(__clang__)
#define VSPLAN_NO_AUTOVECTORIZE __attribute__((optimize("no-tree-vectorize")))
#else
#define VSPLAN_NO_AUTOVECTORIZE
#endif

namespace vsplan {

namespace {

// sum_{j < N} a[j] x[j] with the products summed as Eigen's unrolled (non-vectorised) reductions do: split in
// halves, recursively.
template <int N>
double TreeDot(const double* a, const double* x) {
  if constexpr (N == 1) {
    return a[0] * x[0];
  } else {
    return TreeDot<N / 2>(a, x) + TreeDot<N - N / 2>(a + N / 2, x + N / 2);
  }
}

// Step K of Eigen's unblocked LU: pivot on the first largest |entry| of column K at or below the diagonal,
// divide the column below it by the pivot, rank-1 update of the trailing block. (The last step, K = 5, has
// nothing to do.)
// Not vectorised: the trailing update of step K + 1 starts one column later than that of step K, so paired loads
// would straddle the previous step's paired stores and stall on every row (the arithmetic is elementwise: the
// same either way).
template <int K>
VSPLAN_NO_AUTOVECTORIZE void FactorStep(double (&lu)[6][6], int (&perm)[5], double* sign) {
  int p = K;
  double biggest = std::abs(lu[K][K]);
  for (int i = K + 1; i < 6; ++i) {
    if (std::abs(lu[i][K]) > biggest) {
      biggest = std::abs(lu[i][K]);
      p = i;
    }
  }
  perm[K] = p;
  if (biggest != 0.0) {
    if (p != K) {
      for (int j = 0; j < 6; ++j) std::swap(lu[K][j], lu[p][j]);
      *sign = -*sign;
    }
    for (int i = K + 1; i < 6; ++i) lu[i][K] /= lu[K][K];
  }
  for (int i = K + 1; i < 6; ++i) {
    for (int j = K + 1; j < 6; ++j) lu[i][j] -= lu[i][K] * lu[K][j];
  }
  if constexpr (K < 4) FactorStep<K + 1>(lu, perm, sign);
}

template <int I>
void Forward(const double (&lu)[6][6], double* x) {  // unit lower: x_I -= sum_{j < I} L_Ij x_j
  x[I] -= TreeDot<I>(lu[I], x);
  if constexpr (I < 5) Forward<I + 1>(lu, x);
}
template <int I>
void Backward(const double (&lu)[6][6], double* x) {  // upper: x_I = (x_I - sum_{j > I} U_Ij x_j) / U_II
  if constexpr (I < 5) x[I] -= TreeDot<5 - I>(lu[I] + I + 1, x + I + 1);
  x[I] /= lu[I][I];
  if constexpr (I > 0) Backward<I - 1>(lu, x);
}

}  // namespace

VSPLAN_NO_AUTOVECTORIZE void JacobianLu::Factor(const Matrix6d& J) {
  col_norms2_ = 1.0;
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) lu_[i][j] = J(i, j);
  }
  for (int j = 0; j < 6; ++j) col_norms2_ *= J.col(j).squaredNorm();
  double sign = 1.0;
  FactorStep<0>(lu_, perm_, &sign);
  // Eigen's product order for the determinant.
  det_ = sign * ((lu_[0][0] * (lu_[1][1] * lu_[2][2])) * (lu_[3][3] * (lu_[4][4] * lu_[5][5])));
}

double JacobianLu::Ratio() const {
  const double r = col_norms2_ > 0.0 ? std::abs(det_) / std::sqrt(col_norms2_) : 0.0;
  return std::isfinite(r) ? r : 0.0;
}

bool JacobianLu::WellConditioned(double min_ratio) const {
  return det_ * det_ >= (min_ratio * min_ratio) * col_norms2_;  // false for NaN
}

// A^{-1} b: the row swaps, then the unit-lower and the upper triangular solves (row by row, as Eigen's
// unrolled solver for a fixed-size vector).
Vector6d JacobianLu::Solve(const Vector6d& b) const {
  double x[6];
  for (int k = 0; k < 6; ++k) x[k] = b(k);
  for (int k = 0; k < 5; ++k) std::swap(x[k], x[perm_[k]]);
  Forward<1>(lu_, x);
  Backward<5>(lu_, x);
  return Eigen::Map<const Vector6d>(x);
}

// J = P^T L U, so J^T x = b is U^T z = b (forward), L^T w = z (backward, unit diagonal), x = P^T w.
Vector6d JacobianLu::SolveTransposed(const Vector6d& b) const {
  double x[6];
  for (int k = 0; k < 6; ++k) x[k] = b(k);
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < i; ++j) x[i] -= lu_[j][i] * x[j];
    x[i] /= lu_[i][i];
  }
  for (int i = 4; i >= 0; --i) {
    for (int j = i + 1; j < 6; ++j) x[i] -= lu_[j][i] * x[j];
  }
  for (int k = 4; k >= 0; --k) std::swap(x[k], x[perm_[k]]);
  return Eigen::Map<const Vector6d>(x);
}

Vector6d ApplyM(const ThetaUTrig& trig, const Eigen::Matrix3d& R, const Vector6d& dY, double translation_scale) {
  Vector6d out;
  out.head<3>() = translation_scale * (R.transpose() * dY.head<3>());
  out.tail<3>() = trig.RightJacobian() * dY.tail<3>();
  return out;
}

bool JointPathStep(const Matrix6d& J, const Vector6d& Y, const Vector6d& dY, double min_ratio,
                   double translation_scale, Joints* dq, double* ratio) {
  return JointPathStep(JacobianLu(J), Y, dY, min_ratio, translation_scale, dq, ratio);
}

bool JointPathStep(const JacobianLu& lu, const Vector6d& Y, const Vector6d& dY, double min_ratio,
                   double translation_scale, Joints* dq, double* ratio) {
  if (ratio != nullptr) *ratio = lu.Ratio();
  if (!lu.WellConditioned(min_ratio)) return false;
  const Joints step = lu.Solve(ApplyM(Y, dY, translation_scale));
  if (!step.allFinite()) return false;
  *dq = step;
  return true;
}

}  // namespace vsplan
