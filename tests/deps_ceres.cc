// Ceres smoke test; the only file of deps_test that includes Ceres headers.
#include <cmath>
#include <exception>
#include <vector>

#include <ceres/ceres.h>

#include "deps_smoke.h"

namespace vsplan::deps {
namespace {

struct ExpResidual {
  ExpResidual(double x, double y) : x_(x), y_(y) {}
  template <typename T>
  bool operator()(const T* const m, const T* const c, T* residual) const {
    residual[0] = T(y_) - exp(m[0] * T(x_) + c[0]);
    return true;
  }
  double x_;
  double y_;
};

}  // namespace

bool CeresSmoke(double m_true, double c_true, double* m, double* c, std::string* error) {
  try {
    *m = 0.0;
    *c = 0.0;
    ceres::Problem problem;
    for (int i = 0; i < 50; ++i) {
      const double x = 0.1 * i;
      const double y = std::exp(m_true * x + c_true);
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<ExpResidual, 1, 1, 1>(new ExpResidual(x, y)), nullptr,
          m, c);
    }
    ceres::Solver::Options options;
    options.linear_solver_type = ceres::DENSE_QR;
    options.logging_type = ceres::SILENT;
    options.minimizer_progress_to_stdout = false;
    options.max_num_iterations = 200;
    options.function_tolerance = 1e-16;
    options.gradient_tolerance = 1e-16;
    options.parameter_tolerance = 1e-16;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    if (!summary.IsSolutionUsable() || summary.termination_type != ceres::CONVERGENCE) {
      *error = "Ceres: " + summary.BriefReport();
      return false;
    }
    return true;
  } catch (const std::exception& e) {
    *error = std::string("Ceres threw: ") + e.what();
    return false;
  }
}

}  // namespace vsplan::deps
