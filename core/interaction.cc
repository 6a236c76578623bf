#include "core/interaction.h"

#include <Eigen/Cholesky>
#include <Eigen/SVD>

namespace vsplan {

Eigen::Matrix<double, 2, 6> PointInteraction(const Camera& cam, double x, double y, double Z) {
  Eigen::Matrix<double, 2, 6> Lm;  // interaction of the normalised point (x, y)
  const double iz = 1.0 / Z;
  Lm << -iz, 0.0, x * iz, x * y, -(1.0 + x * x), y,  //
      0.0, -iz, y * iz, 1.0 + y * y, -x * y, -x;
  Eigen::Matrix2d a;
  a << cam.au, cam.auv, 0.0, cam.av;
  return a * Lm;
}

void StackedInteraction(const Camera& cam, const ImageVec& s, const PointVec& Z, InteractionMat* L) {
  const int n = static_cast<int>(Z.size());
  L->resize(2 * n, 6);
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector2d m = cam.PixelToNormalised(s.segment<2>(2 * j));
    L->block<2, 6>(2 * j, 0) = PointInteraction(cam, m.x(), m.y(), Z(j));
  }
}

bool PseudoInverseSolve(const InteractionMat& L, const ImageVec& b, Vector6d* x) {
  const Matrix6d LtL = L.transpose() * L;
  const Vector6d Ltb = L.transpose() * b;
  Eigen::LDLT<Matrix6d> ldlt(LtL);
  if (ldlt.info() != Eigen::Success) return false;
  // Reject a (numerically) rank-deficient L: smallest pivot relative to the largest.
  const auto d = ldlt.vectorD().cwiseAbs();
  if (!(d.minCoeff() > 1e-12 * d.maxCoeff())) return false;
  *x = ldlt.solve(Ltb);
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
