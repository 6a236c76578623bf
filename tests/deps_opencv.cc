// OpenCV smoke test; the only file of deps_test that includes OpenCV headers.
#include <exception>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "deps_smoke.h"

namespace vsplan::deps {

bool OpencvSmoke(const std::array<double, 3>& rvec, const std::array<double, 3>& tvec,
                 std::array<double, 3>* rvec_out, std::array<double, 3>* tvec_out,
                 std::string* error) {
  try {
    // A 0.2 m square target in its z = 0 plane, in SOLVEPNP_IPPE's required coplanar layout.
    const std::vector<cv::Point3d> object = {
        {-0.1, -0.1, 0.0}, {0.1, -0.1, 0.0}, {0.1, 0.1, 0.0}, {-0.1, 0.1, 0.0}};
    const cv::Matx33d k(800.0, 0.0, 320.0,  //
                        0.0, 800.0, 240.0,  //
                        0.0, 0.0, 1.0);
    const cv::Mat dist = cv::Mat::zeros(1, 5, CV_64F);
    const cv::Vec3d r_true(rvec[0], rvec[1], rvec[2]);
    const cv::Vec3d t_true(tvec[0], tvec[1], tvec[2]);
    std::vector<cv::Point2d> image;
    cv::projectPoints(object, r_true, t_true, k, dist, image);

    cv::Vec3d r_est, t_est;
    if (!cv::solvePnP(object, image, k, dist, r_est, t_est, false, cv::SOLVEPNP_IPPE)) {
      *error = "OpenCV: solvePnP(SOLVEPNP_IPPE) returned false";
      return false;
    }
    for (int i = 0; i < 3; ++i) {
      (*rvec_out)[i] = r_est[i];
      (*tvec_out)[i] = t_est[i];
    }
    return true;
  } catch (const cv::Exception& e) {
    *error = std::string("OpenCV threw: ") + e.what();
    return false;
  } catch (const std::exception& e) {
    *error = std::string("OpenCV threw std::exception: ") + e.what();
    return false;
  }
}

}  // namespace vsplan::deps
