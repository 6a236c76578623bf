#include "core/interaction.h"

#include <algorithm>
#include <cmath>
#include <limits>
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

// L^T L (its lower triangle) and L^T b, summed in the order Eigen 3.4 sums `L.transpose() * L` and `L.transpose() * b` for these
// types with SSE2 packets of two doubles (the x86-64 baseline), so that the results are the same bit for bit:
// for 8 or more rows Eigen's general matrix product (the gebp kernel with mr = nr = 4: every entry summed over
// the rows in order, except rows 4-5 x columns 0-3, which the one-packet micro kernel sums in two chains,
// even and odd rows over the first multiple of 8, then added, then the remaining rows), and for L^T b its
// coefficient-wise product (a vectorised sum in two packets: rows k mod 4 in four chains over the first
// multiple of 4, chains 0 + 2 and 1 + 3, the next pair of rows, then the two lanes), without the packing and
// blocking of the general product. tests/camera_test.cc checks the solution's bits against Eigen's
// expressions. Fewer than 8 rows: Eigen's expressions as they are.
void NormalMatrix(const InteractionMat& L, double (&out)[6][6]) {
  const int K = static_cast<int>(L.rows());
  const int K8 = K & ~7;
  // Rows outer; inner, the entries (i, j) of column j in pairs i = (0, 1), (2, 3), (4, 5) of two-double vectors
  // (each lane its own sum, in its own order; the upper entries are computed and not used). c[j][p] holds
  // entries (2p, j) and (2p + 1, j); e[j] the odd rows of entries (4..5, j < 4).
  typedef double Pair __attribute__((vector_size(16)));
  Pair c[6][3], e[4];
  for (int j = 0; j < 6; ++j) {
    for (int p = 0; p < 3; ++p) c[j][p] = Pair{0.0, 0.0};
  }
  for (int j = 0; j < 4; ++j) e[j] = Pair{0.0, 0.0};
  for (int k = 0; k < K8; k += 2) {
    Pair a[3], b[3];
    for (int p = 0; p < 3; ++p) {
      a[p] = Pair{L(k, 2 * p), L(k, 2 * p + 1)};
      b[p] = Pair{L(k + 1, 2 * p), L(k + 1, 2 * p + 1)};
    }
    for (int j = 0; j < 6; ++j) {
      const double aj = L(k, j), bj = L(k + 1, j);
      for (int p = 0; p < 3; ++p) {
        c[j][p] += a[p] * aj;
        if (p == 2 && j < 4) {
          e[j] += b[p] * bj;
        } else {
          c[j][p] += b[p] * bj;
        }
      }
    }
  }
  for (int j = 0; j < 4; ++j) c[j][2] += e[j];
  for (int k = K8; k < K; ++k) {
    for (int j = 0; j < 6; ++j) {
      const double aj = L(k, j);
      for (int p = 0; p < 3; ++p) c[j][p] += Pair{L(k, 2 * p), L(k, 2 * p + 1)} * aj;
    }
  }
  for (int j = 0; j < 6; ++j) {
    for (int i = j; i < 6; ++i) out[j][i] = c[j][i / 2][i % 2] + 0.0;  // Eigen adds the sums to the zeroed result
  }
}

void NormalRhs(const InteractionMat& L, const ImageVec& b, double (&Ltb)[6]) {
  const int K = static_cast<int>(L.rows());
  const int K4 = K & ~3;
  // Rows outer; inner, the four chains of each entry as two two-double vectors (rows k, k + 1 and k + 2, k + 3).
  typedef double Pair __attribute__((vector_size(16)));
  Pair lo[6], hi[6];
  for (int i = 0; i < 6; ++i) {
    lo[i] = Pair{L(0, i), L(1, i)} * Pair{b(0), b(1)};
    hi[i] = Pair{L(2, i), L(3, i)} * Pair{b(2), b(3)};
  }
  for (int k = 4; k < K4; k += 4) {
    const Pair b01{b(k), b(k + 1)}, b23{b(k + 2), b(k + 3)};
    for (int i = 0; i < 6; ++i) {
      lo[i] += Pair{L(k, i), L(k + 1, i)} * b01;
      hi[i] += Pair{L(k + 2, i), L(k + 3, i)} * b23;
    }
  }
  for (int i = 0; i < 6; ++i) {
    Pair p = lo[i] + hi[i];  // chains 0 + 2 and 1 + 3
    if (K - K4 >= 2) p += Pair{L(K4, i), L(K4 + 1, i)} * Pair{b(K4), b(K4 + 1)};
    double s = p[0] + p[1];
    for (int k = K4 + 2; k < K; ++k) s += L(k, i) * b(k);
    Ltb[i] = s;
  }
}

// Eigen 3.4's LDLT<Matrix6d> (diagonal pivoting, lower triangle) and its solve, written out for the 6 x 6 case
// with the same operations in the same order: the same factor, the same success test and the same solution, bit
// for bit (tests/camera_test.cc), without the general code's dynamic-size blocks and products. a_[c][r] is
// entry (r, c), column-major as in Eigen; only the lower triangle is read.
class PivotedLdlt6 {
 public:
  // Factors the lower triangle of A; false where Eigen's info() is not Success.
  bool Factor(const double (&A)[6][6]) {
    for (int c = 0; c < 6; ++c) {
      for (int r = c; r < 6; ++r) a_[c][r] = A[c][r];
    }
    return Step<0>(false, true);
  }

  double d(int i) const { return a_[i][i]; }

  // x = A^-1 b as LDLT::solve: P, the unit lower solve (rows as Eigen's unrolled sums of strided rows, pairwise),
  // D^-1 (0 where |d| <= DBL_MIN), the unit upper solve (rows of L^T contiguous: sums in packets of two, then the
  // remainder), P^T.
  void Solve(const double (&b)[6], Vector6d* out) const {
    double x[6];
    for (int i = 0; i < 6; ++i) x[i] = b[i];
    for (int k = 0; k < 6; ++k) std::swap(x[k], x[t_[k]]);
    auto l = [&](int i, int j) { return a_[j][i] * x[j]; };  // L(i, j) x_j
    x[1] -= l(1, 0);
    x[2] -= l(2, 0) + l(2, 1);
    x[3] -= l(3, 0) + (l(3, 1) + l(3, 2));
    x[4] -= (l(4, 0) + l(4, 1)) + (l(4, 2) + l(4, 3));
    x[5] -= (l(5, 0) + l(5, 1)) + (l(5, 2) + (l(5, 3) + l(5, 4)));
    for (int i = 0; i < 6; ++i) {
      if (std::abs(a_[i][i]) > std::numeric_limits<double>::min()) {
        x[i] /= a_[i][i];
      } else {
        x[i] = 0.0;
      }
    }
    auto u = [&](int i, int j) { return a_[i][j] * x[j]; };  // L^T(i, j) x_j = L(j, i) x_j
    x[4] -= u(4, 5);
    x[3] -= u(3, 4) + u(3, 5);
    x[2] -= (u(2, 3) + u(2, 4)) + u(2, 5);
    x[1] -= (u(1, 2) + u(1, 4)) + (u(1, 3) + u(1, 5));
    x[0] -= ((u(0, 1) + u(0, 3)) + (u(0, 2) + u(0, 4))) + u(0, 5);
    for (int k = 5; k >= 0; --k) std::swap(x[k], x[t_[k]]);
    for (int i = 0; i < 6; ++i) (*out)(i) = x[i];
  }

 private:
  // Column K of the factor (unrolled at compile time: the loops have constant bounds but for the pivot's swap).
  template <int K>
  bool Step(bool found_zero_pivot, bool ok) {
    // The largest diagonal entry of the trailing corner (the first of equal ones) becomes the pivot.
    int big = K;
    double big_abs = std::abs(a(K, K));
    for (int i = K + 1; i < 6; ++i) {
      if (std::abs(a(i, i)) > big_abs) {
        big_abs = std::abs(a(i, i));
        big = i;
      }
    }
    t_[K] = big;
    if (big != K) {  // the symmetric swap of K and big, within the lower triangle
      for (int j = 0; j < K; ++j) std::swap(a(K, j), a(big, j));
      for (int i = big + 1; i < 6; ++i) std::swap(a(i, K), a(i, big));
      std::swap(a(K, K), a(big, big));
      for (int i = K + 1; i < big; ++i) std::swap(a(i, K), a(big, i));
    }
    if constexpr (K > 0) {
      double temp[K];
      for (int i = 0; i < K; ++i) temp[i] = a(i, i) * a(K, i);
      double dot = a(K, 0) * temp[0];  // A10 * temp: a strided row, summed in order
      for (int i = 1; i < K; ++i) dot += a(K, i) * temp[i];
      a(K, K) -= dot;
      for (int r = K + 1; r < 6; ++r) {  // A21 -= A20 * temp: Eigen's matrix-vector kernel, from 0
        double c = 0.0;
        for (int i = 0; i < K; ++i) c += a(r, i) * temp[i];
        a(r, K) = a(r, K) + -1.0 * c;
      }
    }
    const double akk = a(K, K);
    const bool pivot_is_valid = std::abs(akk) > 0.0;
    if (K == 0 && !pivot_is_valid) {  // a zero diagonal: Eigen stops here
      for (int j = 0; j < 6; ++j) {
        t_[j] = j;
        for (int i = j + 1; i < 6; ++i) ok = ok && a(i, j) == 0.0;
      }
      return ok;
    }
    if (pivot_is_valid) {
      for (int r = K + 1; r < 6; ++r) a(r, K) /= akk;
    } else {
      for (int r = K + 1; r < 6; ++r) ok = ok && a(r, K) == 0.0;
    }
    if (found_zero_pivot && pivot_is_valid) {
      ok = false;
    } else if (!pivot_is_valid) {
      found_zero_pivot = true;
    }
    if constexpr (K < 5) {
      return Step<K + 1>(found_zero_pivot, ok);
    } else {
      return ok;
    }
  }

  double& a(int r, int c) { return a_[c][r]; }
  double a_[6][6];
  int t_[6];
};

}  // namespace

bool PseudoInverseSolve(const InteractionMat& L, const ImageVec& b, Vector6d* x) {
  if (L.rows() >= 8 && b.size() == L.rows()) {
    double LtL[6][6], Ltb[6];
    NormalMatrix(L, LtL);
    NormalRhs(L, b, Ltb);
    PivotedLdlt6 ldlt;
    if (ldlt.Factor(LtL)) {
      // Fast path while the normal equations are well conditioned: smallest pivot relative to the largest.
      double dmin = std::abs(ldlt.d(0)), dmax = dmin;
      for (int i = 1; i < 6; ++i) {
        dmin = std::min(dmin, std::abs(ldlt.d(i)));
        dmax = std::max(dmax, std::abs(ldlt.d(i)));
      }
      if (dmin > kNormalEquationsMinPivotRatio * dmax) {
        ldlt.Solve(Ltb, x);
        if (x->allFinite()) return true;
      }
    }
    return RankRevealingSolve(L, b, x);
  }
  const Matrix6d LtL = L.transpose() * L;
  const Vector6d Ltb = L.transpose() * b;
  Eigen::LDLT<Matrix6d> ldlt(LtL);
  if (ldlt.info() == Eigen::Success) {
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
// Not auto-vectorised (GCC only): paired loads of y and inv_d right after the scalar stores of the elimination
// stalled on store forwarding; the arithmetic is elementwise, the same either way.
#if defined(__GNUC__) && !defined(__clang__)
__attribute__((optimize("no-tree-vectorize")))
#endif
// The loops are unrolled (GCC's unroll pragma; the same operations in the same order): as loops, their index
// arithmetic and branches were a third of the instructions.
bool NormalEquations::Solve(Vector6d* x) const {
  double A[6][6];
  double y[6];
#pragma GCC unroll 6
  for (int i = 0; i < 6; ++i) {
#pragma GCC unroll 6
    for (int j = 0; j <= i; ++j) A[i][j] = A_[i][j];
    y[i] = Ltb_[i];
  }
  double inv_d[6];
  if (!LdltStep<0>(A, inv_d)) return false;
  // Reject a (numerically) rank-deficient L: smallest pivot relative to the largest.
  double dmin = A[0][0], dmax = dmin;
#pragma GCC unroll 6
  for (int k = 1; k < 6; ++k) {
    dmin = std::min(dmin, A[k][k]);
    dmax = std::max(dmax, A[k][k]);
  }
  if (!(dmin > 1e-12 * dmax)) return false;
#pragma GCC unroll 6
  for (int i = 1; i < 6; ++i) {  // L z = y
#pragma GCC unroll 6
    for (int j = 0; j < i; ++j) y[i] -= A[i][j] * y[j];
  }
#pragma GCC unroll 6
  for (int i = 0; i < 6; ++i) y[i] *= inv_d[i];  // D^{-1}
#pragma GCC unroll 6
  for (int i = 4; i >= 0; --i) {  // L^T x = z
#pragma GCC unroll 6
    for (int j = i + 1; j < 6; ++j) y[i] -= A[j][i] * y[j];
  }
  bool finite = true;
#pragma GCC unroll 6
  for (int i = 0; i < 6; ++i) {
    (*x)(i) = y[i];
    finite = finite && std::isfinite(y[i]);
  }
  return finite;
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
