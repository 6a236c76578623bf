#include "core/interaction.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <Eigen/SVD>

namespace vsplan {

void StackedInteraction(const Camera& cam, const ImageVec& s, const PointVec& Z, InteractionMat* L) {
  const int n = static_cast<int>(Z.size());
  L->resize(2 * n, 6);
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector2d m = cam.PixelToNormalised(s.segment<2>(2 * j));
    L->block<2, 6>(2 * j, 0) = PointInteraction(cam, m.x(), m.y(), Z(j));
  }
}

namespace {

// L^T L and L^T b, summed in the order Eigen 3.4 sums `L.transpose() * L` and `L.transpose() * b` for these
// types with SSE2 packets of two doubles (the x86-64 baseline), so that the results are the same bit for bit:
// for 8 or more rows Eigen's general matrix product (the gebp kernel with mr = nr = 4: every entry summed over
// the rows in order, except rows 4-5 x columns 0-3, which the one-packet micro kernel sums in two chains,
// even and odd rows over the first multiple of 8, then added, then the remaining rows), and for L^T b its
// coefficient-wise product (a vectorised sum in two packets: rows k mod 4 in four chains over the first
// multiple of 4, chains 0 + 2 and 1 + 3, the next pair of rows, then the two lanes). Without the packing and
// blocking of the general product this is about 5 times faster (tests/camera_test.cc checks the bits against
// Eigen's expressions). Fewer than 8 rows: Eigen's expressions as they are.
void NormalMatrix(const InteractionMat& L, Matrix6d* LtL) {
  const int K = static_cast<int>(L.rows());
  const int K8 = K & ~7;
  // Rows outer, the 36 sums inner (independent chains, each in its own order); c[j][i] is entry (i, j).
  double c[6][6] = {}, d[4][2] = {};  // d: the odd rows of entries (4..5, 0..3)
  for (int k = 0; k < K8; k += 2) {
    double a[6], b[6];
    for (int i = 0; i < 6; ++i) {
      a[i] = L(k, i);
      b[i] = L(k + 1, i);
    }
    for (int j = 0; j < 6; ++j) {
      for (int i = 0; i < 6; ++i) {
        c[j][i] += a[i] * a[j];
        if (i >= 4 && j < 4) {
          d[j][i - 4] += b[i] * b[j];
        } else {
          c[j][i] += b[i] * b[j];
        }
      }
    }
  }
  for (int j = 0; j < 4; ++j) {
    for (int i = 4; i < 6; ++i) c[j][i] += d[j][i - 4];
  }
  for (int k = K8; k < K; ++k) {
    double a[6];
    for (int i = 0; i < 6; ++i) a[i] = L(k, i);
    for (int j = 0; j < 6; ++j) {
      for (int i = 0; i < 6; ++i) c[j][i] += a[i] * a[j];
    }
  }
  for (int j = 0; j < 6; ++j) {
    for (int i = 0; i < 6; ++i) (*LtL)(i, j) = c[j][i] + 0.0;  // Eigen adds the sums to the zeroed result
  }
}

void NormalRhs(const InteractionMat& L, const ImageVec& b, Vector6d* Ltb) {
  const int K = static_cast<int>(L.rows());
  const int K4 = K & ~3;
  // Rows outer, the 6 x 4 chains inner.
  double a[6][4];
  for (int i = 0; i < 6; ++i) {
    for (int r = 0; r < 4; ++r) a[i][r] = L(r, i) * b(r);
  }
  for (int k = 4; k < K4; k += 4) {
    for (int i = 0; i < 6; ++i) {
      for (int r = 0; r < 4; ++r) a[i][r] += L(k + r, i) * b(k + r);
    }
  }
  for (int i = 0; i < 6; ++i) {
    double a0 = a[i][0] + a[i][2], a1 = a[i][1] + a[i][3];
    if (K - K4 >= 2) {
      a0 += L(K4, i) * b(K4);
      a1 += L(K4 + 1, i) * b(K4 + 1);
    }
    double s = a0 + a1;
    for (int k = K4 + 2; k < K; ++k) s += L(k, i) * b(k);
    (*Ltb)(i) = s;
  }
}

}  // namespace

bool PseudoInverseSolve(const InteractionMat& L, const ImageVec& b, Vector6d* x) {
  Matrix6d LtL;
  Vector6d Ltb;
  if (L.rows() >= 8 && b.size() == L.rows()) {
    NormalMatrix(L, &LtL);
    NormalRhs(L, b, &Ltb);
  } else {
    LtL = L.transpose() * L;
    Ltb = L.transpose() * b;
  }
  Eigen::LDLT<Matrix6d> ldlt(LtL);
  if (ldlt.info() == Eigen::Success) {
    // Fast path while the normal equations are well conditioned: smallest pivot relative to the largest.
    const auto d = ldlt.vectorD().cwiseAbs();
    if (d.minCoeff() > kNormalEquationsMinPivotRatio * d.maxCoeff()) {
      *x = ldlt.solve(Ltb);
      if (x->allFinite()) return true;
    }
  }
  return RankRevealingSolve(L, b, x);
}

bool RankRevealingSolve(const InteractionMat& L, const ImageVec& b, Vector6d* x) {
  if (L.rows() < 6 || b.size() != L.rows() || !L.allFinite() || !b.allFinite()) return false;
  // L = Q [R ; 0], so L^+ b = R^+ (Q^T b)_{0..5} and the singular values of L are those of R.
  const Eigen::HouseholderQR<InteractionMat> qr(L);
  ImageVec c = b;
  c.applyOnTheLeft(qr.householderQ().adjoint());
  const Matrix6d R = qr.matrixQR().topRows<6>().triangularView<Eigen::Upper>();
  const Eigen::JacobiSVD<Matrix6d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vector6d sv = svd.singularValues();
  if (!(sv(0) > 0.0)) return false;  // L = 0: no direction is observed
  Vector6d y = svd.matrixU().transpose() * c.head<6>();
  for (int i = 0; i < 6; ++i) y(i) = sv(i) > kPseudoInverseRelTol * sv(0) ? y(i) / sv(i) : 0.0;
  *x = svd.matrixV() * y;
  return x->allFinite();
}

namespace {

// Step K of a right-looking LDLT of the symmetric 6 x 6 A (lower triangle used): pivot K, column K of L and the
// update of the trailing block, unrolled at compile time; one division per pivot. False at a pivot that is not
// positive (L^T L is positive semi-definite: a zero or negative pivot is rank deficiency, or NaN).
template <int K>
bool LdltStep(double (&A)[6][6], double (&inv_d)[6]) {
  if (!(A[K][K] > 0.0)) return false;
  inv_d[K] = 1.0 / A[K][K];
  for (int i = K + 1; i < 6; ++i) {
    const double l = A[i][K] * inv_d[K];
    for (int j = K + 1; j <= i; ++j) A[i][j] -= l * A[j][K];  // A[j][K] not yet scaled
  }
  for (int i = K + 1; i < 6; ++i) A[i][K] *= inv_d[K];
  if constexpr (K < 5) {
    return LdltStep<K + 1>(A, inv_d);
  } else {
    return true;
  }
}

}  // namespace

// LDLT without pivoting of the accumulated lower triangle. The pivots of an unpivoted LDLT of a positive
// semi-definite matrix are its successive Schur complements, so a (numerically) rank-deficient L^T L shows a
// pivot that is tiny against the largest, as with Eigen::LDLT's diagonal pivoting.
bool NormalEquations::Solve(Vector6d* x) const {
  double A[6][6];
  double y[6];
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j <= i; ++j) A[i][j] = A_[i][j];
    y[i] = Ltb_[i];
  }
  double inv_d[6];
  if (!LdltStep<0>(A, inv_d)) return false;
  // Reject a (numerically) rank-deficient L: smallest pivot relative to the largest.
  double dmin = A[0][0], dmax = dmin;
  for (int k = 1; k < 6; ++k) {
    dmin = std::min(dmin, A[k][k]);
    dmax = std::max(dmax, A[k][k]);
  }
  if (!(dmin > 1e-12 * dmax)) return false;
  for (int i = 1; i < 6; ++i) {  // L z = y
    for (int j = 0; j < i; ++j) y[i] -= A[i][j] * y[j];
  }
  for (int i = 0; i < 6; ++i) y[i] *= inv_d[i];  // D^{-1}
  for (int i = 4; i >= 0; --i) {  // L^T x = z
    for (int j = i + 1; j < 6; ++j) y[i] -= A[j][i] * y[j];
  }
  for (int i = 0; i < 6; ++i) (*x)(i) = y[i];
  return x->allFinite();
}

Matrix6d PseudoInverse6(const Matrix6d& A, double tol) {
  Eigen::JacobiSVD<Matrix6d> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vector6d sv = svd.singularValues();
  Vector6d inv = Vector6d::Zero();
  for (int i = 0; i < 6; ++i) {
    if (sv(i) > tol * sv(0)) inv(i) = 1.0 / sv(i);
  }
  return svd.matrixV() * inv.asDiagonal() * svd.matrixU().transpose();
}

}  // namespace vsplan
