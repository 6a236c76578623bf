// Issue 13: the OMPL and NLopt families and the estimators are modules loaded on first use (core/plugin.h). The
// host's registry declares their planners without loading them; what it declares must be what the modules
// register, and a module must be found, loaded once, and report the file it failed to find.
#include <cstdlib>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "core/plugin.h"
#include "estimators/estimators_module.h"

namespace vsplan {
namespace {

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + ";";
  return s;
}

std::string Describe(const PlannerSpec& s) {
  std::string d = s.name + "|" + s.description + "|" + Join(s.option_keys) + "|";
  for (const auto& o : s.options) d += o.key + "=" + o.default_value + " " + o.unit + " (" + o.allowed + ") " + o.help + ";";
  for (const auto& r : s.retired_options) d += "retired " + r.first + ": " + r.second + ";";
  const PlannerCapabilities& c = s.capabilities;
  d += "|caps " + std::to_string(c.plans_path) + std::to_string(c.keeps_visibility) + std::to_string(c.keeps_joint_limits) +
       std::to_string(c.deterministic) + std::to_string(c.unknown_target);
  return d;
}

class PlannerModule : public ::testing::TestWithParam<const char*> {};

TEST_P(PlannerModule, DeclaresInTheHostExactlyWhatTheModuleRegisters) {
  const std::string module = GetParam();
  std::string error;
  const Registry* loaded = ModuleRegistry(module, &error);
  ASSERT_NE(loaded, nullptr) << error;
  ASSERT_FALSE(loaded->Names().empty());
  std::set<std::string> declared;
  for (const auto& n : BuiltinRegistry().Names()) {
    if (n.rfind(module + "_", 0) == 0) declared.insert(n);
  }
  const std::vector<std::string> names = loaded->Names();
  EXPECT_EQ(declared, std::set<std::string>(names.begin(), names.end()));
  for (const auto& n : names) {
    const PlannerSpec* host = BuiltinRegistry().Find(n);
    ASSERT_NE(host, nullptr) << n;
    EXPECT_EQ(Describe(*host), Describe(*loaded->Find(n)));
  }
}

TEST_P(PlannerModule, TheHostFactoryBuildsTheModulesPlannerAndPassesItsMessages) {
  const std::string module = GetParam();
  const std::string name = module == std::string("ompl") ? "ompl_rrtconnect" : "nlopt_slsqp";
  std::string error;
  auto p = BuiltinRegistry().Create(name, Options{}, &error);
  ASSERT_NE(p, nullptr) << error;
  EXPECT_EQ(p->name(), name);
  Options bad;
  bad.Set("time_s", "-1");  // refused by the module's option table, message through the host
  EXPECT_EQ(BuiltinRegistry().Create(name, bad, &error), nullptr);
  EXPECT_NE(error.find("time_s"), std::string::npos) << error;
}

INSTANTIATE_TEST_SUITE_P(Families, PlannerModule, ::testing::Values("ompl", "nlopt"));

TEST(Modules, LoadedOncePerProcess) {
  std::string error;
  void* a = LoadModule("ompl", &error);
  ASSERT_NE(a, nullptr) << error;
  EXPECT_EQ(LoadModule("ompl", &error), a);
  EXPECT_EQ(ModuleRegistry("ompl", &error), ModuleRegistry("ompl", &error));
}

TEST(Modules, TheEstimatorsTableIsComplete) {
  std::string error;
  void* entry = ModuleSymbol(kEstimatorsModule, kEstimatorsEntryPoint, &error);
  ASSERT_NE(entry, nullptr) << error;
  const EstimatorsApi* api = reinterpret_cast<EstimatorsEntry>(entry)(kEstimatorsApiVersion);
  ASSERT_NE(api, nullptr);
  EXPECT_TRUE(api->estimate_pose && api->estimate_homography && api->decompose_homography &&
              api->plane_distance_ratios && api->reconstruct_non_planar);
  EXPECT_EQ(reinterpret_cast<EstimatorsEntry>(entry)(kEstimatorsApiVersion + 1), nullptr);
}

TEST(Modules, AMissingModuleIsAnErrorNamingTheFileAndTheFolders) {
  ::setenv("VSPLAN_MODULE_DIR", "/nonexistent/vsplan_modules", 1);
  std::string error;
  EXPECT_EQ(LoadModule("no_such_family", &error), nullptr);
  ::unsetenv("VSPLAN_MODULE_DIR");
  EXPECT_NE(error.find("libvsplan_no_such_family.so"), std::string::npos) << error;
  EXPECT_NE(error.find("/nonexistent/vsplan_modules"), std::string::npos) << error;
  // The failure is kept: the same message again, without a search.
  std::string again;
  EXPECT_EQ(LoadModule("no_such_family", &again), nullptr);
  EXPECT_EQ(again, error);
}

TEST(Modules, SearchedBesideTheExecutableFirstThenInTheBuildTree) {
  ::unsetenv("VSPLAN_MODULE_DIR");
  const std::vector<std::string> dirs = ModuleSearchPath();
  ASSERT_EQ(dirs.size(), 2u);
  EXPECT_NE(dirs[0].find("lib/vsplan"), std::string::npos) << dirs[0];
  EXPECT_NE(dirs[1].find("lib/vsplan"), std::string::npos) << dirs[1];
  ::setenv("VSPLAN_MODULE_DIR", "/somewhere", 1);
  EXPECT_EQ(ModuleSearchPath(), std::vector<std::string>{"/somewhere"});
  ::unsetenv("VSPLAN_MODULE_DIR");
}

}  // namespace
}  // namespace vsplan
