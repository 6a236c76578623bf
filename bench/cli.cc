#include "bench/cli.h"

#include <climits>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "bench/generate.h"
#include "bench/runner.h"
#include "bench/provenance.h"
#include "bench/slurm.h"
#include "bench/tables.h"
#include "bench/writers.h"
#include "core/log.h"
#include "core/plugin.h"
#include "pipeline/run.h"
#include "core/scenario.h"
#include "core/text.h"

namespace vsplan {

int RunCli(int argc, char** argv, std::ostream& out, std::ostream& err) {
  CLI::App app{"vsplan: path planning for robust image-based visual servoing"};
  app.require_subcommand(1);
  app.fallthrough();  // --plugin is accepted before or after the subcommand
  std::vector<std::string> plugins;
  app.add_option("--plugin", plugins, "Load planners from a plugin library (repeatable; docs/writing_a_planner.md)");
  bool version = false;
  app.add_flag("--version", version, "Print the version, the source revision and the libraries, and exit");
  // Messages on stderr (progress, warnings, OMPL's), results on stdout (docs/cli.md, "Logging").
  std::string log_level_text;
  int verbose_count = 0, quiet_count = 0;
  app.add_option("--log-level", log_level_text, "Messages on stderr from this level up: trace, debug, info (default), warn, error, off");
  app.add_flag("-v", verbose_count, "More messages: -v debug, -vv trace");
  app.add_flag("-q,--quiet", quiet_count, "Fewer messages: -q warnings and errors only (no progress), -qq errors only");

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
  // One value per --set (allow_extra_args(false)), so that --set may come before or after the scenario.
  run->add_option("--set", sets, "Override a scenario key: key.path=value (repeatable)")->allow_extra_args(false);
  run->add_option("--out", out_dir, "Output folder (trajectory.csv, plan.csv, summary.json)")->required();

  // vsplan bench SUITE --out DIR [--jobs N] [--shard I/N] [--resume]; vsplan bench merge --out DIR SHARD_DIR...
  // (docs/bench.md)
  auto* bench = app.add_subcommand("bench", "Run a benchmark suite (docs/bench.md)");
  BenchOptions bench_opts;
  std::string shard_text;
  bench->add_option("suite", bench_opts.suite_path, "Suite file (YAML)");
  bench->add_option("--out", bench_opts.out_dir, "Output folder (runs.csv, summary.csv, table.md, ...)");
  bench->add_option("--jobs", bench_opts.jobs, "Worker threads (default: the number of hardware threads)")
      ->check(CLI::Range(1, 4096));
  bench->add_option("--shard", shard_text, "Run only shard I of N: the cases with index % N == I - 1");
  bench->add_flag("--resume", bench_opts.resume, "Complete an interrupted run in --out");
  // vsplan bench SUITE --out DIR --slurm TASKS [...]: a Slurm job array plus a merge job (bench/slurm.h)
  SlurmOptions slurm;
  bench->add_option("--slurm", slurm.tasks, "Submit the suite to Slurm as a job array of TASKS shards and a merge job into --out");
  bench->add_option("--slurm-cpus", slurm.cpus_per_task, "--slurm: cpus per array task, passed to --jobs (default 2)");
  bench->add_option("--slurm-time", slurm.time, "--slurm: time limit of each job (default 01:00:00)");
  bench->add_option("--slurm-mem", slurm.mem, "--slurm: memory of each job (default 2G)");
  bench->add_option("--slurm-partition", slurm.partition, "--slurm: partition (default: the cluster's)");
  bench->add_option("--slurm-option", slurm.extra, "--slurm: any other sbatch option KEY=VALUE (repeatable)");
  bench->add_flag("--dry-run", slurm.dry_run, "--slurm: write the sbatch scripts and print the commands, submit nothing");
  bench->require_subcommand(0, 1);
  auto* merge = bench->add_subcommand("merge", "Join the outputs of shards into one folder: merge --out DIR SHARD_DIR...");
  MergeOptions merge_opts;
  merge->add_option("--out", merge_opts.out_dir, "Output folder (a new folder, or a previous merge output)")->required();
  merge->add_option("shard_dirs", merge_opts.shard_dirs, "Shard folders")->required();
  merge->add_flag("--allow-partial", merge_opts.allow_partial, "Merge although cases are missing (the tables say so)");
  merge->add_flag("--force", merge_opts.force, "Allow --out to replace an existing bench (shard or suite) folder");

  // vsplan generate FAMILY --seed S --index I [--param k=v ...] --out case.yaml (docs/bench.md)
  auto* generate = app.add_subcommand("generate", "Write one case of a generated scenario family as a scenario file");
  std::string family, generate_out;
  // --seed and --index are read as text and parsed strictly below (CLI11 would wrap -1 and overflow silently).
  std::string generate_seed_text = "1", generate_index_text;
  std::vector<std::string> params;
  generate->add_option("family", family, "Family (docs/bench.md, Generated families)")->required();
  generate->add_option("--seed", generate_seed_text, "Family seed (default 1)");
  generate->add_option("--index", generate_index_text, "Case index, from 0")->required();
  generate->add_option("--param", params, "Family parameter key=value (repeatable)");
  generate->add_option("--out", generate_out, "Scenario file to write")->required();

  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--version") {  // before the subcommand check: `vsplan --version` alone
      out << VersionText();
      return kExitOk;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) {
      out << app.help();
      return kExitOk;
    }
    err << "vsplan: " << OneLineMessage(e.what()) << '\n';
    return kExitBadInput;
  }
  LogLevel log_level = LogLevel::kInfo;
  if (!log_level_text.empty() && !LogLevelFromString(log_level_text, &log_level)) {
    err << "vsplan: --log-level: '" << OneLineMessage(log_level_text)
        << "' is not a level (trace, debug, info, warn, error, off)\n";
    return kExitBadInput;
  }
  if ((!log_level_text.empty()) + (verbose_count > 0) + (quiet_count > 0) > 1) {
    err << "vsplan: --log-level, -v and -q exclude each other\n";
    return kExitBadInput;
  }
  if (verbose_count > 0) log_level = verbose_count == 1 ? LogLevel::kDebug : LogLevel::kTrace;
  if (quiet_count > 0) log_level = quiet_count == 1 ? LogLevel::kWarn : LogLevel::kError;
  const LogSinkScope log_scope(&err, log_level);

  for (const auto& path : plugins) {
    std::string why;
    if (!LoadPlugin(path, MutableBuiltinRegistry(), &why)) {
      err << "vsplan: " << OneLineMessage(why) << '\n';
      return kExitBadInput;
    }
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

  if (bench->parsed()) {
    if (merge->parsed()) return MergeBench(merge_opts, out, err);
    if (bench_opts.suite_path.empty() || bench_opts.out_dir.empty()) {
      err << "vsplan: bench: a SUITE file and --out DIR are required (or: vsplan bench merge --out DIR SHARD_DIR...)\n";
      return kExitBadInput;
    }
    if (bench->count("--slurm") > 0) {
      if (!shard_text.empty() || bench_opts.resume || bench->count("--jobs") > 0) {
        err << "vsplan: bench: --slurm makes its own shards: --shard, --resume and --jobs do not apply "
               "(--slurm-cpus sets the jobs of each task)\n";
        return kExitBadInput;
      }
      slurm.suite_path = bench_opts.suite_path;
      slurm.out_dir = bench_opts.out_dir;
      return RunSlurm(slurm, out, err);
    }
    for (const char* flag : {"--slurm-cpus", "--slurm-time", "--slurm-mem", "--slurm-partition", "--slurm-option",
                             "--dry-run"}) {
      if (bench->count(flag) > 0) {
        err << "vsplan: bench: " << flag << " applies only with --slurm TASKS\n";
        return kExitBadInput;
      }
    }
    std::string why;
    if (!shard_text.empty() && !ParseShard(shard_text, &bench_opts.shard_index, &bench_opts.shard_count, &why)) {
      err << "vsplan: bench: " << OneLineMessage(why) << '\n';
      return kExitBadInput;
    }
    bench_opts.plugins = plugins;
    return RunBench(bench_opts, out, err);
  }

  if (generate->parsed()) {
    std::uint64_t generate_seed = 1;
    long long generate_index = 0;
    std::string problem;
    if (!ParseUnsigned64(generate_seed_text, &generate_seed, &problem)) {
      err << "vsplan: generate: --seed: " << OneLineMessage(problem) << '\n';
      return kExitBadInput;
    }
    if (!ParseDecimalInteger(generate_index_text, 0, LONG_MAX - 1, &generate_index, &problem)) {
      err << "vsplan: generate: --index: " << OneLineMessage(problem) << '\n';
      return kExitBadInput;
    }
    std::vector<std::pair<std::string, std::string>> kv;
    long count = static_cast<long>(generate_index) + 1;  // random_displacement: the count does not change a case
    bool has_count = false;
    for (const auto& p : params) {
      const auto eq = p.find('=');
      if (eq == std::string::npos || eq == 0) {
        err << "vsplan: generate: --param '" << OneLineMessage(p) << "': expected key=value\n";
        return kExitBadInput;
      }
      const std::string k = p.substr(0, eq), v = p.substr(eq + 1);
      if (k == "count") {
        long long c = 0;
        if (!ParseDecimalInteger(v, 1, 100000000, &c, &problem)) {
          err << "vsplan: generate: count: " << OneLineMessage(problem) << '\n';
          return kExitBadInput;
        }
        count = static_cast<long>(c);
        has_count = true;
      } else {
        kv.emplace_back(k, v);
      }
    }
    if (family == "optical_axis_rotation" && !has_count) {
      err << "vsplan: generate: count: required for optical_axis_rotation (--param count=N, the number of angles)\n";
      return kExitBadInput;
    }
    FamilyConfig config;
    std::string yaml, why;
    if (!MakeFamilyConfig(family, generate_seed, count, kv, &config, &why) ||
        !GenerateCaseYaml(config, generate_index, &yaml, &why)) {
      err << "vsplan: generate: " << OneLineMessage(why) << '\n';
      return kExitBadInput;
    }
    std::error_code ec;
    const std::filesystem::path parent = std::filesystem::absolute(generate_out, ec).parent_path();
    if (!ec) std::filesystem::create_directories(parent, ec);
    if (ec || !WriteFileAtomically(generate_out, yaml, &why)) {
      err << "vsplan: " << OneLineMessage(ec ? generate_out + ": " + ec.message() : why) << '\n';
      return kExitIoError;
    }
    out << "generate " << GeneratedCaseName(config, generate_index) << ": " << generate_out << '\n';
    return kExitOk;
  }

  Scenario sc;
  std::string error;
  // The output folder first: a refused --out costs nothing and changes nothing.
  if (!CheckOutputTarget(out_dir, OutputKind::kRun, &error)) {
    err << "vsplan: " << OneLineMessage(error) << '\n';
    return kExitBadInput;
  }
  if (!LoadScenario(scenario_path, sets, &sc, &error)) {
    err << "vsplan: " << OneLineMessage(error) << '\n';
    return kExitBadInput;
  }
  LogDebug("run: " + scenario_path + ": scenario " + sc.name + " loaded, planning and simulating");
  RunOutput result;
  if (!RunScenario(sc, registry, planner, &result, &error)) {
    err << "vsplan: " << OneLineMessage(scenario_path + ": planner: " + error) << '\n';
    return kExitBadInput;
  }
  if (result.summary.status == Status::kInvalidInput) {  // refused (by the planner, or the run's limits): bad input
    const std::string why = result.plan.status == Status::kInvalidInput
                                ? "planner " + result.summary.planner + " refuses the problem (invalid_input): " +
                                      result.plan.message
                                : "the run is refused (invalid_input): " + result.summary.message;
    err << "vsplan: " << OneLineMessage(scenario_path + ": " + why) << '\n';
    return kExitBadInput;
  }
  const RobotModel* robot = sc.has_robot ? &sc.robot : nullptr;
  bool refused = false;
  const bool ok = WriteFolderAtomically(
      out_dir, OutputKind::kRun,
      [&](const std::string& dir, std::string* why) {
        return WritePlanCsv(result, robot, dir + "/plan.csv", why) &&
               WriteTrajectoryCsv(result, robot, dir + "/trajectory.csv", why) &&
               WriteSummaryJson(result.summary, dir + "/summary.json", why);
      },
      &error, &refused);
  if (!ok) {
    err << "vsplan: " << OneLineMessage(error) << '\n';
    return refused ? kExitBadInput : kExitIoError;
  }
  const RunSummary& s = result.summary;
  for (const std::string& k : s.unused_keys) {
    LogWarn(OneLineMessage(scenario_path + ": " + k + ": not used by planner '" + s.planner +
                           "' (listed in summary.json unused_keys)"));
  }
  LogInfo("run: wrote " + out_dir + " (plan.csv, trajectory.csv, summary.json)");
  out << OneLineMessage(sc.name) << " " << s.planner << ": " << ToString(s.status) << " (plan " << ToString(s.plan_status)
      << (s.plan_check == PlanCheck::kLeavesImage || s.plan_check == PlanCheck::kJointLimit
              ? std::string(", plan check ") + ToString(s.plan_check)
              : std::string())
      << ", " << s.n_poses << " poses, planned margin " << s.planned_min_margin_px << " px, tracked margin "
      << s.tracked_min_margin_px << " px, max tracking error " << s.max_tracking_error_px << " px, final error "
      << s.final_error_px << " px)";
  if (!s.message.empty()) out << " " << OneLineMessage(s.message);
  out << '\n';
  return kExitOk;
}

}  // namespace vsplan
