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

// inv = a^{-1} as its adjugate over its determinant (one division); returns the determinant (inv is not finite
// when it is 0).
template <int R0, int C0>
double Inverse3(const double (&a)[3][3], double (&m)[6][6]) {
  auto inv = [&m](int i, int j) -> double& { return m[R0 + i][C0 + j]; };
  const double c00 = a[1][1] * a[2][2] - a[1][2] * a[2][1];
  const double c01 = a[1][2] * a[2][0] - a[1][0] * a[2][2];
  const double c02 = a[1][0] * a[2][1] - a[1][1] * a[2][0];
  const double det = a[0][0] * c00 + a[0][1] * c01 + a[0][2] * c02;
  const double id = 1.0 / det;
  inv(0, 0) = c00 * id;
  inv(1, 0) = c01 * id;
  inv(2, 0) = c02 * id;
  inv(0, 1) = (a[0][2] * a[2][1] - a[0][1] * a[2][2]) * id;
  inv(1, 1) = (a[0][0] * a[2][2] - a[0][2] * a[2][0]) * id;
  inv(2, 1) = (a[0][1] * a[2][0] - a[0][0] * a[2][1]) * id;
  inv(0, 2) = (a[0][1] * a[1][2] - a[0][2] * a[1][1]) * id;
  inv(1, 2) = (a[0][2] * a[1][0] - a[0][0] * a[1][2]) * id;
  inv(2, 2) = (a[0][0] * a[1][1] - a[0][1] * a[1][0]) * id;
  return det;
}

// y = m x and y = m^T x for the 3 x 3 block of a 6 x 6 array at row R0, column C0.
template <int R0, int C0>
inline void Mul3(const double (&a)[6][6], const double* x, double* y) {
  for (int i = 0; i < 3; ++i) y[i] = (a[R0 + i][C0] * x[0] + a[R0 + i][C0 + 1] * x[1]) + a[R0 + i][C0 + 2] * x[2];
}
template <int R0, int C0>
inline void MulT3(const double (&a)[6][6], const double* x, double* y) {
  for (int i = 0; i < 3; ++i) y[i] = (a[R0][C0 + i] * x[0] + a[R0 + 1][C0 + i] * x[1]) + a[R0 + 2][C0 + i] * x[2];
}
inline void Cross(const double* a, const double* b, double* c) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

}  // namespace

void JacobianLu::Factor(const Matrix6d& J, JacobianStructure structure, const Eigen::Vector3d& wrist_to_camera) {
  if (structure == JacobianStructure::kGeneral) {
    Factor(J);
    return;
  }
  structure_ = structure;
  double norms2 = 1.0;
  for (int j = 0; j < 6; ++j) norms2 *= J.col(j).squaredNorm();
  col_norms2_ = norms2;
  double a[3][3], w[3][3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      a[i][j] = J(i, j);
      w[i][j] = J(3 + i, 3 + j);
    }
  }
  if (structure == JacobianStructure::kSphericalWrist) {
    // T J: the linear rows become the twist at the wrist centre, v + r x w; they vanish in the wrist columns.
    const double r[3] = {wrist_to_camera(0), wrist_to_camera(1), wrist_to_camera(2)};
    for (int k = 0; k < 3; ++k) lu_[k][3] = r[k];
    for (int j = 0; j < 3; ++j) {
      const double wj[3] = {J(3, j), J(4, j), J(5, j)};
      double rw[3];
      Cross(r, wj, rw);
      for (int i = 0; i < 3; ++i) {
        a[i][j] += rw[i];
        lu_[3 + i][j] = wj[i];  // B
      }
    }
  } else {
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) lu_[3 + i][j] = J(i, 3 + j);  // X
    }
  }
  det_ = Inverse3<0, 0>(a, lu_) * Inverse3<3, 3>(w, lu_);  // det T = 1
}

VSPLAN_NO_AUTOVECTORIZE void JacobianLu::Factor(const Matrix6d& J) {
  structure_ = JacobianStructure::kGeneral;
  double norms2 = 1.0;  // a local: J may alias *this for all the compiler knows (no store per column)
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) lu_[i][j] = J(i, j);
  }
  for (int j = 0; j < 6; ++j) norms2 *= J.col(j).squaredNorm();
  col_norms2_ = norms2;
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
  if (structure_ != JacobianStructure::kGeneral) return SolveBlocks(b);
  double x[6];
  for (int k = 0; k < 6; ++k) x[k] = b(k);
  for (int k = 0; k < 5; ++k) std::swap(x[k], x[perm_[k]]);
  Forward<1>(lu_, x);
  Backward<5>(lu_, x);
  return Eigen::Map<const Vector6d>(x);
}

// J = P^T L U, so J^T x = b is U^T z = b (forward), L^T w = z (backward, unit diagonal), x = P^T w.
Vector6d JacobianLu::SolveTransposed(const Vector6d& b) const {
  if (structure_ != JacobianStructure::kGeneral) return SolveTransposedBlocks(b);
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

// J dq = b is (T J) dq = T b.
Vector6d JacobianLu::SolveBlocks(const Vector6d& b) const {
  const double bt[3] = {b(0), b(1), b(2)}, bb[3] = {b(3), b(4), b(5)};
  double c[3], top[3], bot[3], o[3];
  if (structure_ == JacobianStructure::kSphericalWrist) {  // [[A, 0], [B, W]] dq = (b_t + r x b_w, b_w)
    const double r[3] = {lu_[0][3], lu_[1][3], lu_[2][3]};
    double rb[3];
    Cross(r, bb, rb);
    for (int i = 0; i < 3; ++i) c[i] = bt[i] + rb[i];
    Mul3<0, 0>(lu_, c, top);
    Mul3<3, 0>(lu_, top, o);
    for (int i = 0; i < 3; ++i) c[i] = bb[i] - o[i];
    Mul3<3, 3>(lu_, c, bot);
  } else {  // [[A, X], [0, W]] dq = b
    Mul3<3, 3>(lu_, bb, bot);
    Mul3<3, 0>(lu_, bot, o);
    for (int i = 0; i < 3; ++i) c[i] = bt[i] - o[i];
    Mul3<0, 0>(lu_, c, top);
  }
  Vector6d out;
  out << top[0], top[1], top[2], bot[0], bot[1], bot[2];
  return out;
}

// J^T x = b is (T J)^T y = b with x = T^T y.
Vector6d JacobianLu::SolveTransposedBlocks(const Vector6d& b) const {
  const double bt[3] = {b(0), b(1), b(2)}, bb[3] = {b(3), b(4), b(5)};
  double c[3], top[3], bot[3], o[3];
  if (structure_ == JacobianStructure::kSphericalWrist) {  // [[A^T, B^T], [0, W^T]] y = b, x = (y_t, y_w - r x y_t)
    MulT3<3, 3>(lu_, bb, bot);
    MulT3<3, 0>(lu_, bot, o);
    for (int i = 0; i < 3; ++i) c[i] = bt[i] - o[i];
    MulT3<0, 0>(lu_, c, top);
    const double r[3] = {lu_[0][3], lu_[1][3], lu_[2][3]};
    double ry[3];
    Cross(r, top, ry);
    for (int i = 0; i < 3; ++i) bot[i] -= ry[i];
  } else {  // [[A^T, 0], [X^T, W^T]] x = b
    MulT3<0, 0>(lu_, bt, top);
    MulT3<3, 0>(lu_, top, o);
    for (int i = 0; i < 3; ++i) c[i] = bb[i] - o[i];
    MulT3<3, 3>(lu_, c, bot);
  }
  Vector6d out;
  out << top[0], top[1], top[2], bot[0], bot[1], bot[2];
  return out;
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
