// Smoke tests for the third-party libraries the planners and estimators build on.
// Each function lives in its own translation unit (deps_<lib>.cc) that alone includes that
// library's headers; this header uses only std types. Each returns true on success and
// fills *error otherwise. No function throws.
#ifndef VSPLAN_TESTS_DEPS_SMOKE_H_
#define VSPLAN_TESTS_DEPS_SMOKE_H_

#include <array>
#include <string>

namespace vsplan::deps {

// OMPL: RRTConnect in a 2-D box [0,10]^2 from (1,5) to (9,5) around a disc obstacle of
// radius 2 at (5,5). Returns whether an exact solution was found within 1 s; sets the
// path length, the straight-line start-goal distance and whether every path state is valid.
bool OmplSmoke(double* path_length, double* straight_distance, bool* path_valid,
               std::string* error);

// NLopt: LD_SLSQP on min (x0-1)^2 + (x1-2)^2 s.t. x0 + x1 <= 2 from (0,0), analytic gradients.
bool NloptSmoke(std::array<double, 2>* x, double* f, std::string* error);

// Ceres: fits y = exp(m x + c) to 50 noiseless samples x_i = i/10 of the true (m, c),
// starting from (0, 0). Sets the estimated (m, c).
bool CeresSmoke(double m_true, double c_true, double* m, double* c, std::string* error);

// OpenCV: projects 4 coplanar points (z = 0) with a pinhole camera at the given pose
// (Rodrigues rotation vector, translation), then recovers the pose with solvePnP IPPE.
bool OpencvSmoke(const std::array<double, 3>& rvec, const std::array<double, 3>& tvec,
                 std::array<double, 3>* rvec_out, std::array<double, 3>* tvec_out,
                 std::string* error);

}  // namespace vsplan::deps

#endif  // VSPLAN_TESTS_DEPS_SMOKE_H_
