#include "bench/cli.h"

#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "bench/writers.h"
#include "core/run.h"
#include "core/scenario.h"

namespace vsplan {

int RunCli(int argc, char** argv, std::ostream& out, std::ostream& err) {
  CLI::App app{"vsplan: path planning for robust image-based visual servoing"};
  app.require_subcommand(1);

  auto* list = app.add_subcommand("list", "List registered components");
  std::string what;
  bool verbose = false;
  list->add_option("what", what, "What to list: planners")->required()->check(CLI::IsMember({"planners"}));
  list->add_flag("--verbose", verbose, "Add the description and options of each");

  auto* run = app.add_subcommand("run", "Run one scenario end to end");
  std::string scenario_path, planner, out_dir;
  std::vector<std::string> sets;
  run->add_option("scenario", scenario_path, "Scenario file (YAML)")->required();
  run->add_option("--planner", planner, "Planner name (overrides planner.name)");
  run->add_option("--set", sets, "Override a scenario key: key.path=value (repeatable)");
  run->add_option("--out", out_dir, "Output folder (trajectory.csv, plan.csv, summary.json)")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) {
      out << app.help();
      return kExitOk;
    }
    err << "vsplan: " << e.what() << '\n';
    return kExitBadInput;
  }

  const Registry& registry = BuiltinRegistry();
  if (list->parsed()) {
    for (const auto& name : registry.Names()) {
      out << name;
      if (verbose) {
        const PlannerSpec* s = registry.Find(name);
        out << "\t" << s->description << "\toptions:";
        for (const auto& k : s->option_keys) out << ' ' << k;
      }
      out << '\n';
    }
    return kExitOk;
  }

  Scenario sc;
  std::string error;
  if (!LoadScenario(scenario_path, sets, &sc, &error)) {
    err << "vsplan: " << error << '\n';
    return kExitBadInput;
  }
  RunOutput result;
  if (!RunScenario(sc, registry, planner, &result, &error)) {
    err << "vsplan: " << scenario_path << ": planner: " << error << '\n';
    return kExitBadInput;
  }
  const RobotModel* robot = sc.has_robot ? &sc.robot : nullptr;
  const bool ok = WriteFolderAtomically(
      out_dir,
      [&](const std::string& dir, std::string* why) {
        return WritePlanCsv(result, robot, dir + "/plan.csv", why) &&
               WriteTrajectoryCsv(result, robot, dir + "/trajectory.csv", why) &&
               WriteSummaryJson(result.summary, dir + "/summary.json", why);
      },
      &error);
  if (!ok) {
    err << "vsplan: " << error << '\n';
    return kExitIoError;
  }
  const RunSummary& s = result.summary;
  out << sc.name << " " << s.planner << ": " << ToString(s.status) << " (plan " << ToString(s.plan_status)
      << ", " << s.n_poses << " poses, planned margin " << s.planned_min_margin_px << " px, tracked margin "
      << s.tracked_min_margin_px << " px, max tracking error " << s.max_tracking_error_px << " px, final error "
      << s.final_error_px << " px)";
  if (!s.message.empty()) out << " " << s.message;
  out << '\n';
  return kExitOk;
}

}  // namespace vsplan
