// OMPL smoke test; the only file of deps_test that includes OMPL headers.
#include <cmath>
#include <exception>
#include <memory>

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "deps_smoke.h"

namespace vsplan::deps {

bool OmplSmoke(double* path_length, double* straight_distance, bool* path_valid,
               std::string* error) {
  namespace ob = ompl::base;
  namespace og = ompl::geometric;
  *path_length = 0.0;
  *straight_distance = 0.0;
  *path_valid = false;
  try {
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(42);  // Deterministic runs; only effective before the first RNG is built.

    auto space = std::make_shared<ob::RealVectorStateSpace>(2);
    ob::RealVectorBounds bounds(2);
    bounds.setLow(0.0);
    bounds.setHigh(10.0);
    space->setBounds(bounds);

    og::SimpleSetup ss(space);
    constexpr double kCx = 5.0, kCy = 5.0, kRadius = 2.0;
    ss.setStateValidityChecker([](const ob::State* state) {
      const auto* s = state->as<ob::RealVectorStateSpace::StateType>();
      return std::hypot(s->values[0] - kCx, s->values[1] - kCy) > kRadius;
    });

    ob::ScopedState<ob::RealVectorStateSpace> start(space), goal(space);
    start[0] = 1.0;
    start[1] = 5.0;
    goal[0] = 9.0;
    goal[1] = 5.0;
    ss.setStartAndGoalStates(start, goal);
    ss.setPlanner(std::make_shared<og::RRTConnect>(ss.getSpaceInformation()));
    *straight_distance = space->distance(start.get(), goal.get());

    const ob::PlannerStatus status = ss.solve(1.0);
    if (status != ob::PlannerStatus::EXACT_SOLUTION || !ss.haveExactSolutionPath()) {
      *error = "OMPL: no exact solution, status " + status.asString();
      return false;
    }
    const og::PathGeometric& path = ss.getSolutionPath();
    *path_length = path.length();
    *path_valid = path.check();
    return true;
  } catch (const std::exception& e) {
    *error = std::string("OMPL threw: ") + e.what();
    return false;
  }
}

}  // namespace vsplan::deps
