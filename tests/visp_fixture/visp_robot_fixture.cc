// Writes ViSP's own forward kinematics and Jacobians of the Viper 850 and the Afma6 at seeded joint vectors
// (tests/visp_fixture/visp_robots.txt), so that tests/robot_fixture_test.cc can compare vsplan's models
// (core/robot.h, docs/robots.md) with ViSP's without ViSP. Built only when find_package(VISP) finds ViSP
// (tests/CMakeLists.txt); run by hand: visp_robot_fixture > tests/visp_fixture/visp_robots.txt
//
// What is written is ViSP's, in ViSP's conventions; the test maps them to vsplan's:
//   fMe  flange (end-effector) pose in ViSP's reference frame f (vpViper::get_fMe, vpAfma6::get_fMe);
//   eJe  the flange twist (v, w) in the flange frame per joint velocity (get_eJe);
//   fJe  the flange twist (v of the flange origin, w) in f (get_fJe).
// Each robot is written twice: as ViSP has it, and with the parameters where vsplan's model differs set to
// vsplan's (docs/robots.md), through a subclass since ViSP keeps them protected: the Viper 850's d6 (ViSP
// 3.5: 0.1816 m, vsplan: 0.080 m), the Afma6's wrist (`_long_56`, `_coupl_56`: vsplan 0.1 m, no coupling).
#include <cstdio>
#include <random>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpConfig.h>
#include <visp3/robot/vpAfma6.h>
#include <visp3/robot/vpViper850.h>

namespace {

class Afma6Access : public vpAfma6 {
 public:
  void SetWrist(double long_56, double coupl_56) {
    _long_56 = long_56;
    _coupl_56 = coupl_56;
  }
  double long_56() const { return _long_56; }
  double coupl_56() const { return _coupl_56; }
};

void PrintRow(const char* robot, const vpColVector& q, const vpHomogeneousMatrix& fMe, const vpMatrix& eJe,
              const vpMatrix& fJe) {
  std::printf("%s", robot);
  for (unsigned i = 0; i < 6; ++i) std::printf(" %.17g", q[i]);
  for (unsigned r = 0; r < 3; ++r) {
    for (unsigned c = 0; c < 4; ++c) std::printf(" %.17g", fMe[r][c]);
  }
  for (const vpMatrix* J : {&eJe, &fJe}) {
    for (unsigned r = 0; r < 6; ++r) {
      for (unsigned c = 0; c < 6; ++c) std::printf(" %.17g", (*J)[r][c]);
    }
  }
  std::printf("\n");
}

// `count` joint vectors drawn uniformly within [q_min, q_max] (ViSP's limits) from a fixed seed.
template <class Robot>
void Write(const char* name, const Robot& robot, int count, std::mt19937_64* rng) {
  const vpColVector lo = robot.getJointMin(), hi = robot.getJointMax();
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < count; ++k) {
    vpColVector q(6);
    for (unsigned i = 0; i < 6; ++i) q[i] = lo[i] + u(*rng) * (hi[i] - lo[i]);
    vpHomogeneousMatrix fMe;
    vpMatrix eJe, fJe;
    robot.get_fMe(q, fMe);
    robot.get_eJe(q, eJe);
    robot.get_fJe(q, fJe);
    PrintRow(name, q, fMe, eJe, fJe);
  }
}

class Viper850Access : public vpViper850 {
 public:
  void SetD6(double d6_m) { d6 = d6_m; }
  double flange_d6() const { return d6; }
};

}  // namespace

int main() {
  std::mt19937_64 rng(20261216);
  const Viper850Access viper;
  Viper850Access viper_ours;
  viper_ours.SetD6(0.080);  // vsplan's d6 (docs/robots.md)
  const Afma6Access afma6_visp;
  Afma6Access afma6_ours;
  afma6_ours.SetWrist(0.1, 0.0);
  std::printf("# ViSP %d.%d.%d robot models (tests/visp_fixture/visp_robot_fixture.cc), seed 20261216\n",
              VISP_VERSION_MAJOR, VISP_VERSION_MINOR, VISP_VERSION_PATCH);
  std::printf("# vpAfma6 defaults: _long_56 = %.17g m, _coupl_56 = %.17g\n", afma6_visp.long_56(),
              afma6_visp.coupl_56());
  std::printf("# vpViper850 defaults: d6 = %.17g m\n", viper.flange_d6());
  std::printf("# robot q1..q6 fMe(3x4, row-major) eJe(6x6, row-major) fJe(6x6, row-major)\n");
  Write("viper850_visp", viper, 12, &rng);
  Write("viper850_vsplan_d6", viper_ours, 12, &rng);
  Write("afma6_visp", afma6_visp, 12, &rng);
  Write("afma6_vsplan_wrist", afma6_ours, 12, &rng);
  return 0;
}
