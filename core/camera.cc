#include "core/camera.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace vsplan {

Eigen::Matrix3d Camera::K() const {
  Eigen::Matrix3d A;
  A << au, auv, u0, 0.0, av, v0, 0.0, 0.0, 1.0;
  return A;
}

double Camera::MarginPx(const Eigen::Vector2d& p) const {
  return std::min(std::min(p.x(), width_px - p.x()), std::min(p.y(), height_px - p.y()));
}

double Camera::MinMarginPx(const Eigen::Ref<const Eigen::VectorXd>& s) const {
  double m = std::numeric_limits<double>::infinity();
  for (int j = 0; j < s.size() / 2; ++j) m = std::min(m, MarginPx(s.segment<2>(2 * j)));
  return m;
}

Camera Camera::WithError(double percent) const {
  Camera c = *this;
  const double f = 1.0 + percent / 100.0;
  c.au *= f;
  c.av *= f;
  c.auv *= f;
  c.u0 *= f;
  c.v0 *= f;
  return c;
}

Camera Camera::WithErrors(double au_pc, double av_pc, double auv_pc, double u0_pc, double v0_pc) const {
  Camera c = *this;
  c.au *= 1.0 + au_pc / 100.0;
  c.av *= 1.0 + av_pc / 100.0;
  c.auv *= 1.0 + auv_pc / 100.0;
  c.u0 *= 1.0 + u0_pc / 100.0;
  c.v0 *= 1.0 + v0_pc / 100.0;
  return c;
}

bool Camera::IsValid(std::string* error) const {
  std::ostringstream os;
  if (!(std::isfinite(au) && std::isfinite(av) && std::isfinite(auv) && std::isfinite(u0) && std::isfinite(v0))) {
    os << "intrinsic parameters must be finite";
  } else if (!(au > 0.0)) {
    os << "a_u must be > 0, got " << au;
  } else if (!(av > 0.0)) {
    os << "a_v must be > 0, got " << av;
  } else if (width_px <= 0 || height_px <= 0) {
    os << "image size must be positive, got " << width_px << " x " << height_px;
  } else {
    return true;
  }
  if (error) *error = os.str();
  return false;
}

bool ProjectPoints(const Camera& cam, const Pose& cTo, const Points3& X_o, ImageVec* s, PointVec* Z,
                   double min_depth_m) {
  const int n = static_cast<int>(X_o.cols());
  if (s) s->resize(2 * n);
  if (Z) Z->resize(n);
  bool ok = true;
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector3d X = cTo.Apply(X_o.col(j));
    if (X.z() <= min_depth_m) ok = false;
    if (s) s->segment<2>(2 * j) = cam.Project(X);
    if (Z) (*Z)(j) = X.z();
  }
  return ok;
}

}  // namespace vsplan
