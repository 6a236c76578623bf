// NLopt smoke test; the only file of deps_test that includes NLopt headers.
#include <exception>
#include <vector>

#include <nlopt.hpp>

#include "deps_smoke.h"

namespace vsplan::deps {
namespace {

// f(x) = (x0 - 1)^2 + (x1 - 2)^2.
double Objective(unsigned /*n*/, const double* x, double* grad, void* /*data*/) {
  if (grad != nullptr) {
    grad[0] = 2.0 * (x[0] - 1.0);
    grad[1] = 2.0 * (x[1] - 2.0);
  }
  return (x[0] - 1.0) * (x[0] - 1.0) + (x[1] - 2.0) * (x[1] - 2.0);
}

// c(x) = x0 + x1 - 2 <= 0.
double Constraint(unsigned /*n*/, const double* x, double* grad, void* /*data*/) {
  if (grad != nullptr) {
    grad[0] = 1.0;
    grad[1] = 1.0;
  }
  return x[0] + x[1] - 2.0;
}

}  // namespace

bool NloptSmoke(std::array<double, 2>* x, double* f, std::string* error) {
  try {
    nlopt::opt opt(nlopt::LD_SLSQP, 2);
    opt.set_min_objective(Objective, nullptr);
    opt.add_inequality_constraint(Constraint, nullptr, 1e-12);
    opt.set_xtol_abs(1e-12);
    opt.set_ftol_abs(1e-15);
    opt.set_maxeval(200);
    std::vector<double> xv = {0.0, 0.0};
    double fv = 0.0;
    const nlopt::result result = opt.optimize(xv, fv);
    (*x)[0] = xv[0];
    (*x)[1] = xv[1];
    *f = fv;
    if (result < 0) {
      *error = "NLopt: failure code " + std::to_string(static_cast<int>(result));
      return false;
    }
    return true;
  } catch (const std::exception& e) {  // nlopt::roundoff_limited, forced_stop, std::runtime_error...
    *error = std::string("NLopt threw: ") + e.what();
    return false;
  }
}

}  // namespace vsplan::deps
