// The classical IBVS control step, Tc = -lambda Lhat^+ (s - s*) with Lhat at the current features, done by
// vsplan's Controller and by ViSP 3.5's vpServo::computeControlLaw on the same inputs. Shared by the
// benchmark bench/visp_bench.cc and the test tests/visp_control_test.cc, both built only where ViSP is
// installed (find_package(VISP QUIET); libvisp-dev is not a dependency of vsplan).
//
// The same inputs: the points of a scenario seen from a pose on the straight line (in Y) from its initial to
// its desired pose, their pixels and depths; the same gain; Lhat at the current features with the true depths.
// ViSP works in normalised coordinates, vsplan in pixels. With square pixels and no skew (a_u = a_v, a_uv = 0,
// as in the paper's scenarios) the pixel error and the pixel interaction matrix are the normalised ones times
// a_u, so both laws give the same least-squares twist (up to rounding); with a_u != a_v the pixel law weights
// the rows differently and the twists differ by design.
#pragma once

#include <array>
#include <string>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpColVector.h>
#include <visp3/core/vpPixelMeterConversion.h>
#include <visp3/visual_features/vpFeaturePoint.h>
#include <visp3/vs/vpServo.h>

#include "core/camera.h"
#include "core/control.h"
#include "core/geometry.h"
#include "core/scenario.h"
#include "core/types.h"

namespace vsplan {
namespace visp_compare {

struct Inputs {
  Camera camera;
  double gain = 1.0;  // lambda, 1/s
  ImageVec s_px, s_star_px;
  PointVec Z_m, Z_star_m;
};

// The scenario's points seen at the pose a fraction `fraction` (0 the initial pose, 1 the desired one) of the
// way along the straight line in Y. False when a point is behind the camera or the camera is not square and
// skew-free.
inline bool MakeInputs(const Scenario& sc, double fraction, double gain, Inputs* in, std::string* error) {
  const Camera& cam = sc.camera_true;
  if (cam.au != cam.av || cam.auv != 0.0) {
    *error = "the comparison needs a_u = a_v and a_uv = 0";
    return false;
  }
  in->camera = cam;
  in->gain = gain;
  const Pose desired_T_camera = YToPose((1.0 - fraction) * PoseToY(sc.desired_T_initial));
  if (!ProjectPoints(cam, desired_T_camera.Inverse() * sc.desired_T_target, sc.points_target, &in->s_px,
                     &in->Z_m) ||
      !ProjectPoints(cam, sc.desired_T_target, sc.points_target, &in->s_star_px, &in->Z_star_m)) {
    *error = "a point is behind the camera";
    return false;
  }
  return true;
}

// vsplan's step: Controller::Compute with the classical law, Lhat at the current features.
class VsplanStep {
 public:
  explicit VsplanStep(const Inputs& in) : controller_(Setup(in)) {}
  bool Compute(const ImageVec& s_px, const PointVec& Z_m, Vector6d* twist) {
    return controller_.Compute(0.0, s_px, Z_m, twist);
  }

 private:
  static ControllerSetup Setup(const Inputs& in) {
    ControllerSetup cs;
    cs.camera = in.camera;
    cs.gain = in.gain;
    cs.law = ControlLaw::kIbvsConstant;
    cs.interaction = InteractionAt::kCurrent;
    cs.desired_image_px = in.s_star_px;
    cs.desired_depth_m = in.Z_star_m;
    return cs;
  }
  Controller controller_;
};

// ViSP's step: the current features from the measured pixels (vpPixelMeterConversion, vpFeaturePoint::buildFrom
// with the depth), then vpServo::computeControlLaw (EYEINHAND_CAMERA, CURRENT, PSEUDO_INVERSE, constant
// lambda). The task keeps pointers to the features: not copyable.
class VispStep {
 public:
  explicit VispStep(const Inputs& in)
      : cam_(in.camera.au, in.camera.av, in.camera.u0, in.camera.v0), n_(static_cast<int>(in.Z_m.size())) {
    task_.setServo(vpServo::EYEINHAND_CAMERA);
    task_.setInteractionMatrixType(vpServo::CURRENT, vpServo::PSEUDO_INVERSE);
    task_.setLambda(in.gain);
    for (int j = 0; j < n_; ++j) {
      double x = 0.0, y = 0.0;
      vpPixelMeterConversion::convertPoint(cam_, in.s_star_px(2 * j), in.s_star_px(2 * j + 1), x, y);
      desired_[static_cast<size_t>(j)].buildFrom(x, y, in.Z_star_m(j));
      vpPixelMeterConversion::convertPoint(cam_, in.s_px(2 * j), in.s_px(2 * j + 1), x, y);
      current_[static_cast<size_t>(j)].buildFrom(x, y, in.Z_m(j));
      task_.addFeature(current_[static_cast<size_t>(j)], desired_[static_cast<size_t>(j)]);
    }
  }
  VispStep(const VispStep&) = delete;
  VispStep& operator=(const VispStep&) = delete;
  void Compute(const ImageVec& s_px, const PointVec& Z_m, vpColVector* v) {
    for (int j = 0; j < n_; ++j) {
      double x = 0.0, y = 0.0;
      vpPixelMeterConversion::convertPoint(cam_, s_px(2 * j), s_px(2 * j + 1), x, y);
      current_[static_cast<size_t>(j)].buildFrom(x, y, Z_m(j));
    }
    *v = task_.computeControlLaw();
  }

 private:
  vpCameraParameters cam_;
  int n_;
  std::array<vpFeaturePoint, kMaxPoints> current_, desired_;
  vpServo task_;
};

// max_i |a_i - b_i| / max(1, max_i |b_i|).
inline double RelativeDifference(const Vector6d& a, const vpColVector& b) {
  double diff = 0.0, scale = 1.0;
  for (int i = 0; i < 6; ++i) {
    diff = std::max(diff, std::abs(a(i) - b[static_cast<unsigned>(i)]));
    scale = std::max(scale, std::abs(b[static_cast<unsigned>(i)]));
  }
  return diff / scale;
}

}  // namespace visp_compare
}  // namespace vsplan
