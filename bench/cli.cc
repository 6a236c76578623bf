#include "bench/cli.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "bench/conformance.h"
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

namespace {

// Everything the command line can set, filled by CLI11 (the Define* functions) and read by the Run* stages.
struct CliArgs {
  std::vector<std::string> plugins;  // --plugin, before or after the subcommand
  std::string log_level_text;        // --log-level
  int verbose_count = 0, quiet_count = 0;

  std::string list_what;  // list
  bool list_verbose = false;

  std::string scenario_path, planner, out_dir;  // run
  std::vector<std::string> sets;

  BenchOptions bench;  // bench
  std::string shard_text;
  SlurmOptions slurm;
  MergeOptions merge;  // bench merge

  std::string family, generate_out;  // generate
  bool generate_force = false;
  // --seed and --index are read as text and parsed strictly (CLI11 would wrap -1 and overflow silently).
  std::string generate_seed_text = "1", generate_index_text;
  std::vector<std::string> params;

  std::vector<std::string> conformance_planners;  // conformance --planner
};

struct Commands {
  CLI::App* list = nullptr;
  CLI::App* run = nullptr;
  CLI::App* bench = nullptr;
  CLI::App* merge = nullptr;
  CLI::App* generate = nullptr;
  CLI::App* conformance = nullptr;
};

void Fail(std::ostream& err, const std::string& message) { err << "vsplan: " << OneLineMessage(message) << '\n'; }

// The end of every --help: an example and the exit codes that command can return (bench/cli.h).
std::string Footer(const std::string& example, const std::string& extra_codes = "") {
  return "\nGlobal options (vsplan --help): --plugin LIB, --log-level LEVEL, -v, -q\n\nExample:\n  " + example +
         "\n\nExit status:\n  0  done (a run's own outcome, success or a named failure, is in its files)\n"
         "  2  bad input: one line on stderr naming the file and the key; nothing written\n" +
         extra_codes;
}
const char* const kIoCode = "  3  an output could not be written\n";

void DefineGlobal(CLI::App* app, CliArgs* a) {
  app->require_subcommand(1);
  app->fallthrough();  // the global options are accepted before or after the subcommand
  app->add_option("--plugin", a->plugins, "Load planners from a plugin library (repeatable; docs/writing_a_planner.md)");
  app->add_flag("--version", "Print the version, the source revision and the libraries, and exit");
  // Messages on stderr (progress, warnings, OMPL's), results on stdout (docs/cli.md, "Logging").
  app->add_option("--log-level", a->log_level_text,
                  "Messages on stderr from this level up: trace, debug, info (default), warn, error, off");
  app->add_flag("-v", a->verbose_count, "More messages: -v debug, -vv trace");
  app->add_flag("-q,--quiet", a->quiet_count, "Fewer messages: -q warnings and errors only (no progress), -qq errors only");
  app->footer(Footer("vsplan run bench/scenarios/paper/known_planar.yaml --out out/kp\n"
                     "  vsplan <subcommand> --help   (list, run, bench, generate, conformance)",
                     std::string(kIoCode) + "  4  vsplan bench --slurm: sbatch failed\n"));
}

CLI::App* DefineList(CLI::App* app, CliArgs* a) {
  auto* list = app->add_subcommand("list", "List registered components");
  list->add_option("what", a->list_what, "What to list: planners, or families (the generated scenario families)")
      ->required()
      ->check(CLI::IsMember({"planners", "families"}));
  list->add_flag("--verbose", a->list_verbose, "Add the description and options (a family's parameters) of each");
  list->footer(Footer("vsplan list planners --verbose\n  vsplan list families --verbose"));
  return list;
}

CLI::App* DefineRun(CLI::App* app, CliArgs* a) {
  auto* run = app->add_subcommand("run", "Run one scenario end to end");
  run->add_option("scenario", a->scenario_path, "Scenario file (YAML)")->required();
  run->add_option("--planner", a->planner, "Planner name (overrides planner.name)");
  // One value per --set (allow_extra_args(false)), so that --set may come before or after the scenario.
  run->add_option("--set", a->sets, "Override a scenario key: key.path=value (repeatable)")->allow_extra_args(false);
  run->add_option("--out", a->out_dir, "Output folder (trajectory.csv, plan.csv, summary.json, camera.csv)")->required();
  run->footer(Footer("vsplan run bench/scenarios/paper/known_planar.yaml --planner straight_line "
                     "--set planner.options.n_poses=300 --out out/kp",
                     kIoCode));
  return run;
}

// vsplan bench SUITE --out DIR [--jobs N] [--shard I/N] [--resume] [--slurm TASKS ...];
// vsplan bench merge --out DIR SHARD_DIR... (docs/bench.md)
void DefineBench(CLI::App* app, CliArgs* a, Commands* c) {
  auto* bench = c->bench = app->add_subcommand("bench", "Run a benchmark suite (docs/bench.md)");
  BenchOptions& b = a->bench;
  bench->add_option("suite", b.suite_path, "Suite file (YAML)");
  bench->add_option("--out", b.out_dir, "Output folder (runs.csv, summary.csv, table.md, ...)");
  bench->add_option("--jobs", b.jobs, "Worker threads (default: the number of hardware threads)")->check(CLI::Range(1, 4096));
  bench->add_option("--shard", a->shard_text, "Run only shard I of N: the cases with index % N == I - 1");
  bench->add_flag("--resume", b.resume, "Complete an interrupted run in --out");
  // A Slurm job array plus a merge job (bench/slurm.h)
  SlurmOptions& s = a->slurm;
  bench->add_option("--slurm", s.tasks, "Submit the suite to Slurm as a job array of TASKS shards and a merge job into --out");
  bench->add_option("--slurm-cpus", s.cpus_per_task, "--slurm: cpus per array task, passed to --jobs (default 2)");
  bench->add_option("--slurm-time", s.time, "--slurm: time limit of each job (default 01:00:00)");
  bench->add_option("--slurm-mem", s.mem, "--slurm: memory of each job (default 2G)");
  bench->add_option("--slurm-partition", s.partition, "--slurm: partition (default: the cluster's)");
  bench->add_option("--slurm-option", s.extra, "--slurm: any other sbatch option KEY=VALUE (repeatable)");
  bench->add_flag("--dry-run", s.dry_run, "--slurm: write the sbatch scripts and print the commands, submit nothing");
  bench->require_subcommand(0, 1);
  bench->footer(Footer("vsplan bench bench/suites/smoke.yaml --out out/smoke --jobs 2\n"
                       "  vsplan bench bench/suites/paper.yaml --out out/paper --shard 1/4   (then: bench merge)",
                       std::string(kIoCode) + "  4  --slurm: sbatch failed\n"));
  auto* merge = c->merge =
      bench->add_subcommand("merge", "Join the outputs of shards into one folder: merge --out DIR SHARD_DIR...");
  MergeOptions& m = a->merge;
  merge->add_option("--out", m.out_dir, "Output folder (a new folder, or a previous merge output)")->required();
  merge->add_option("shard_dirs", m.shard_dirs, "Shard folders")->required();
  merge->add_flag("--allow-partial", m.allow_partial, "Merge although cases are missing (the tables say so)");
  merge->add_flag("--force", m.force, "Allow --out to replace an existing bench (shard or suite) folder");
  merge->footer(Footer("vsplan bench merge --out out/paper out/paper-1 out/paper-2 out/paper-3 out/paper-4", kIoCode));
}

// vsplan generate FAMILY --seed S --index I [--param k=v ...] --out case.yaml (docs/bench.md)
CLI::App* DefineGenerate(CLI::App* app, CliArgs* a) {
  auto* generate = app->add_subcommand("generate", "Write one case of a generated scenario family as a scenario file");
  std::string families;
  for (const std::string& f : FamilyNames()) families += (families.empty() ? "" : ", ") + f;
  generate->add_option("family", a->family,
                       "Family: one of " + families + " (vsplan list families --verbose; docs/bench.md, Generated families)")
      ->required();
  generate->add_option("--seed", a->generate_seed_text, "Family seed (default 1)");
  generate->add_option("--index", a->generate_index_text, "Case index, from 0")->required();
  generate->add_option("--param", a->params, "Family parameter key=value (repeatable)");
  generate->add_option("--out", a->generate_out, "Scenario file to write (replaces only a previous output of generate)")
      ->required();
  generate->add_flag("--force", a->generate_force, "Replace an existing regular file that generate did not write");
  generate->footer(Footer("vsplan generate random_displacement --seed 7 --index 3 --out case3.yaml", kIoCode));
  return generate;
}

// vsplan conformance --plugin LIB [--planner NAME ...] (docs/writing_a_planner.md)
CLI::App* DefineConformance(CLI::App* app, CliArgs* a) {
  auto* conformance = app->add_subcommand(
      "conformance", "Run the conformance checks on planners (default: those the --plugin libraries add; no plugin: all)");
  conformance->add_option("--planner", a->conformance_planners, "Check only this planner (repeatable)");
  conformance->footer(Footer("vsplan conformance --plugin build/libvsplan_example_planner.so",
                             "  1  a check failed (one line per check on stdout: PASS, FAIL or SKIP)\n"));
  return conformance;
}

// The help of the deepest subcommand given (`vsplan bench merge --help` is merge's).
std::string HelpOf(const CLI::App& app) {
  for (const CLI::App* sub : app.get_subcommands()) return HelpOf(*sub);
  return app.help();
}

// The level from --log-level, -v or -q (one of them at most); false after one line on `err`.
bool LogLevelOf(const CliArgs& a, LogLevel* level, std::ostream& err) {
  *level = LogLevel::kInfo;
  if (!a.log_level_text.empty() && !LogLevelFromString(a.log_level_text, level)) {
    Fail(err, "--log-level: '" + a.log_level_text + "' is not a level (trace, debug, info, warn, error, off)");
    return false;
  }
  if ((!a.log_level_text.empty()) + (a.verbose_count > 0) + (a.quiet_count > 0) > 1) {
    Fail(err, "--log-level, -v and -q exclude each other");
    return false;
  }
  if (a.verbose_count > 0) *level = a.verbose_count == 1 ? LogLevel::kDebug : LogLevel::kTrace;
  if (a.quiet_count > 0) *level = a.quiet_count == 1 ? LogLevel::kWarn : LogLevel::kError;
  return true;
}

// What a planner promises (PlannerCapabilities), as `list planners --verbose` prints it.
std::string Promises(const PlannerCapabilities& c) {
  std::string p;
  const auto add = [&p](bool on, const char* what) {
    if (on) p += (p.empty() ? "" : ", ") + std::string(what);
  };
  add(c.plans_path, "plans a path");
  add(c.keeps_visibility, "keeps visibility");
  add(c.keeps_joint_limits, "keeps joint limits");
  add(c.deterministic, "deterministic");
  add(c.unknown_target, "unknown target");
  return p.empty() ? "nothing" : p;
}

// vsplan list families: each generated family, its one-line summary and (--verbose) its parameters with
// their defaults, from the generator's own tables (bench/generate.h).
int RunListFamilies(const CliArgs& a, std::ostream& out) {
  for (const std::string& name : FamilyNames()) {
    out << name;
    if (a.list_verbose) {
      out << "\t" << FamilySummary(name) << "\tparameters:";
      for (const auto& kv : FamilyParameterDefaults(name)) out << "\n  " << kv.first << " = " << kv.second;
    }
    out << '\n';
  }
  return kExitOk;
}

int RunList(const CliArgs& a, const Registry& registry, std::ostream& out) {
  if (a.list_what == "families") return RunListFamilies(a, out);
  for (const auto& name : registry.Names()) {
    out << name;
    if (a.list_verbose) {
      const PlannerSpec* s = registry.Find(name);
      out << "\t" << s->description << "\toptions:";
      for (const auto& k : s->option_keys) out << ' ' << k;
      for (const OptionInfo& o : s->options) {  // one line per option, from the planner's option table
        out << "\n  " << o.key << " = " << o.default_value << (o.unit.empty() ? "" : " " + o.unit) << "  ("
            << o.allowed << ")  " << o.help;
      }
      out << "\n  promises: " << Promises(s->capabilities);
    }
    out << '\n';
  }
  return kExitOk;
}

int RunBenchCommand(CliArgs& a, const Commands& c, const Registry& registry, std::ostream& out, std::ostream& err) {
  if (c.merge->parsed()) return MergeBench(a.merge, out, err);
  BenchOptions& b = a.bench;
  if (b.suite_path.empty() || b.out_dir.empty()) {
    Fail(err, "bench: a SUITE file and --out DIR are required (or: vsplan bench merge --out DIR SHARD_DIR...)");
    return kExitBadInput;
  }
  if (c.bench->count("--slurm") > 0) {
    if (!a.shard_text.empty() || b.resume || c.bench->count("--jobs") > 0) {
      Fail(err, "bench: --slurm makes its own shards: --shard, --resume and --jobs do not apply "
                "(--slurm-cpus sets the jobs of each task)");
      return kExitBadInput;
    }
    a.slurm.suite_path = b.suite_path;
    a.slurm.out_dir = b.out_dir;
    return RunSlurm(a.slurm, registry, out, err);
  }
  for (const char* flag : {"--slurm-cpus", "--slurm-time", "--slurm-mem", "--slurm-partition", "--slurm-option",
                           "--dry-run"}) {
    if (c.bench->count(flag) > 0) {
      Fail(err, std::string("bench: ") + flag + " applies only with --slurm TASKS");
      return kExitBadInput;
    }
  }
  std::string why;
  if (!a.shard_text.empty() && !ParseShard(a.shard_text, &b.shard_index, &b.shard_count, &why)) {
    Fail(err, "bench: " + why);
    return kExitBadInput;
  }
  b.plugins = a.plugins;
  return RunBench(b, registry, out, err);
}

// --param k=v into the family's parameters, `count` apart (random_displacement: the count does not change a
// case, so it defaults to index + 1). False with *why.
bool GenerateParams(const CliArgs& a, long long index, std::vector<std::pair<std::string, std::string>>* kv,
                    long* count, std::string* why) {
  *count = static_cast<long>(index) + 1;
  bool has_count = false;
  for (const auto& p : a.params) {
    const auto eq = p.find('=');
    if (eq == std::string::npos || eq == 0) {
      *why = "--param '" + p + "': expected key=value";
      return false;
    }
    const std::string k = p.substr(0, eq), v = p.substr(eq + 1);
    if (k != "count") {
      kv->emplace_back(k, v);
      continue;
    }
    long long c = 0;
    std::string problem;
    if (!ParseDecimalInteger(v, 1, 100000000, &c, &problem)) {
      *why = "count: " + problem;
      return false;
    }
    *count = static_cast<long>(c);
    has_count = true;
  }
  if (a.family == "optical_axis_rotation" && !has_count) {
    *why = "count: required for optical_axis_rotation (--param count=N, the number of angles)";
    return false;
  }
  return true;
}

// May `vsplan generate --out PATH` replace PATH? Absent: yes. A symbolic link, a FIFO, a device, a folder:
// never. A regular file: when its first line is a generated case's header (kGeneratedHeader), or with --force.
bool CheckGenerateTarget(const std::string& path, bool force, std::string* why) {
  namespace fs = std::filesystem;
  if (path.empty()) {
    *why = "--out: an empty file name (give the scenario file to write)";
    return false;
  }
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(path, ec);
  if (ec == std::errc::no_such_file_or_directory || ec == std::errc::not_a_directory || (!ec && !fs::exists(st))) {
    return true;  // absent (a file on the way is reported when the folders are created)
  }
  if (ec) {
    *why = path + ": cannot inspect: " + ec.message() + " (refused, nothing changed)";
    return false;
  }
  if (fs::is_symlink(st) || !fs::is_regular_file(st)) {
    const char* what = fs::is_symlink(st) ? "a symbolic link" : fs::is_directory(st) ? "a folder"
                       : fs::is_fifo(st) ? "a FIFO" : fs::is_character_file(st) || fs::is_block_file(st) ? "a device"
                       : "not a regular file";
    *why = path + ": is " + what + "; --out replaces only a regular file (refused, nothing changed)";
    return false;
  }
  if (force) return true;
  std::ifstream in(path, std::ios::binary);
  std::string first;
  std::getline(in, first);
  if (first.rfind(kGeneratedHeader, 0) == 0) return true;
  *why = path + ": exists and was not written by vsplan generate (its first line is not '" +
         std::string(kGeneratedHeader) + "...'); refused, nothing changed (--force replaces it)";
  return false;
}

int RunGenerate(const CliArgs& a, std::ostream& out, std::ostream& err) {
  std::uint64_t seed = 1;
  long long index = 0;
  std::string problem;
  if (!ParseUnsigned64(a.generate_seed_text, &seed, &problem)) {
    Fail(err, "generate: --seed: " + problem);
    return kExitBadInput;
  }
  if (!ParseDecimalInteger(a.generate_index_text, 0, LONG_MAX - 1, &index, &problem)) {
    Fail(err, "generate: --index: " + problem);
    return kExitBadInput;
  }
  std::vector<std::pair<std::string, std::string>> kv;
  long count = 0;
  FamilyConfig config;
  std::string yaml, why;
  if (!GenerateParams(a, index, &kv, &count, &why) || !MakeFamilyConfig(a.family, seed, count, kv, &config, &why) ||
      !GenerateCaseYaml(config, index, &yaml, &why)) {
    Fail(err, "generate: " + why);
    return kExitBadInput;
  }
  if (!CheckGenerateTarget(a.generate_out, a.generate_force, &why)) {
    Fail(err, "generate: " + why);
    return kExitBadInput;
  }
  std::error_code ec;
  const std::filesystem::path parent = std::filesystem::absolute(a.generate_out, ec).parent_path();
  if (!ec) std::filesystem::create_directories(parent, ec);
  if (ec || !WriteFileAtomically(a.generate_out, yaml, &why)) {
    Fail(err, ec ? a.generate_out + ": " + ec.message() : why);
    return kExitIoError;
  }
  out << "generate " << GeneratedCaseName(config, index) << ": " << a.generate_out << '\n';
  return kExitOk;
}

// One line per planner and check on stdout ("PASS planner check: detail"); exit 1 when a check failed.
int RunConformance(const CliArgs& a, const Registry& registry, const std::vector<std::string>& builtin_names,
                   std::ostream& out, std::ostream& err) {
  std::vector<std::string> planners = a.conformance_planners;
  for (const auto& p : planners) {
    if (registry.Find(p) == nullptr) {
      Fail(err, "conformance: --planner " + p + ": no such planner (vsplan list planners)");
      return kExitBadInput;
    }
  }
  if (planners.empty()) {
    for (const auto& n : registry.Names()) {
      const bool builtin = std::find(builtin_names.begin(), builtin_names.end(), n) != builtin_names.end();
      if (a.plugins.empty() || !builtin) planners.push_back(n);
    }
  }
  const PaperScenarioLoader load = EmbeddedPaperScenarios();
  int failed = 0, total = 0;
  for (const auto& p : planners) {
    for (const auto& check : ConformanceCheckNames()) {
      LogDebug("conformance: " + p + ": " + check);
      const CheckResult r = RunConformanceCheck(check, registry, p, load);
      failed += r.outcome == CheckOutcome::kFailed;
      ++total;
      out << ToString(r.outcome) << ' ' << p << ' ' << check;
      if (!r.detail.empty()) out << ": " << OneLineMessage(r.detail);
      out << '\n' << std::flush;
    }
  }
  LogInfo("conformance: " + std::to_string(total - failed) + " of " + std::to_string(total) + " checks passed or skipped on " +
          std::to_string(planners.size()) + " planner(s)");
  return failed > 0 ? kExitCheckFailed : kExitOk;
}

// A metric of the result line: "12.5 px", or "n/a (WHY)" where it does not apply (null in summary.json, the
// reasons of docs/metrics.md), never "nan px".
std::string PxOrWhy(double v, const char* why) {
  if (!std::isfinite(v)) return std::string("n/a (") + why + ")";
  std::ostringstream os;
  os << v << " px";
  return os.str();
}

// The result line of `vsplan run` (docs/cli.md).
void PrintRunLine(const Scenario& sc, const RunSummary& s, std::ostream& out) {
  const bool simulated = std::isfinite(s.tracked_min_margin_px);
  out << OneLineMessage(sc.name) << " " << s.planner << ": " << ToString(s.status) << " (plan " << ToString(s.plan_status)
      << (s.plan_check == PlanCheck::kLeavesImage || s.plan_check == PlanCheck::kJointLimit
              ? std::string(", plan check ") + ToString(s.plan_check)
              : std::string())
      << ", " << s.n_poses << " poses, planned margin " << PxOrWhy(s.planned_min_margin_px, "the plan has no images")
      << ", tracked margin " << PxOrWhy(s.tracked_min_margin_px, "not simulated") << ", max tracking error "
      << PxOrWhy(s.max_tracking_error_px, simulated ? "the law follows no reference" : "not simulated")
      << ", final error " << PxOrWhy(s.final_error_px, "not simulated") << ")";
  if (!s.message.empty()) out << " " << OneLineMessage(s.message);
  out << '\n';
}

// Checks --out, loads the scenario and runs it; a refused run is bad input. kExitOk or the exit status.
int LoadAndRun(const CliArgs& a, const Registry& registry, Scenario* sc, RunOutput* result, std::ostream& err) {
  std::string error;
  // The output folder first: a refused --out costs nothing and changes nothing.
  if (!CheckOutputTarget(a.out_dir, OutputKind::kRun, &error) || !LoadScenario(a.scenario_path, a.sets, sc, &error)) {
    Fail(err, error);
    return kExitBadInput;
  }
  LogDebug("run: " + a.scenario_path + ": scenario " + sc->name + " loaded, planning and simulating");
  if (!RunScenario(*sc, registry, a.planner, result, &error)) {
    Fail(err, a.scenario_path + ": planner: " + error);
    return kExitBadInput;
  }
  if (result->summary.status == Status::kInvalidInput) {  // refused (by the planner, or the run's limits)
    const std::string why = result->plan.status == Status::kInvalidInput
                                ? "planner " + result->summary.planner + " refuses the problem (invalid_input): " +
                                      result->plan.message
                                : "the run is refused (invalid_input): " + result->summary.message;
    Fail(err, a.scenario_path + ": " + why);
    return kExitBadInput;
  }
  return kExitOk;
}

int RunRun(const CliArgs& a, const Registry& registry, std::ostream& out, std::ostream& err) {
  Scenario sc;
  RunOutput result;
  if (const int code = LoadAndRun(a, registry, &sc, &result, err); code != kExitOk) return code;
  const RobotModel* robot = sc.has_robot ? &sc.robot : nullptr;
  bool refused = false;
  std::string error;
  const bool ok = WriteFolderAtomically(
      a.out_dir, OutputKind::kRun,
      [&](const std::string& dir, std::string* why) {
        return WritePlanCsv(result, robot, dir + "/plan.csv", why) &&
               WriteTrajectoryCsv(result, robot, dir + "/trajectory.csv", why) &&
               WriteSummaryJson(result.summary, dir + "/summary.json", why) &&
               WriteCameraCsv(sc, dir + "/camera.csv", why);
      },
      &error, &refused);
  if (!ok) {
    Fail(err, error);
    return refused ? kExitBadInput : kExitIoError;
  }
  const RunSummary& s = result.summary;
  for (const std::string& k : s.unused_keys) {
    LogWarn(OneLineMessage(a.scenario_path + ": " + k + ": not used by planner '" + s.planner +
                           "' (listed in summary.json unused_keys)"));
  }
  LogInfo("run: wrote " + a.out_dir + " (plan.csv, trajectory.csv, summary.json, camera.csv)");
  PrintRunLine(sc, s, out);
  return kExitOk;
}

}  // namespace

bool StandardOutput::Flush() {
  const char* p = pbase();
  size_t n = static_cast<size_t>(pptr() - pbase());
  while (n > 0 && error_ == 0) {
    const ssize_t w = ::write(1, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      error_ = w < 0 ? errno : EIO;
      break;
    }
    p += w;
    n -= static_cast<size_t>(w);
  }
  setp(buf_, buf_ + sizeof buf_);  // written, or dropped after a failure
  return error_ == 0;
}

StandardOutput::int_type StandardOutput::overflow(int_type c) {
  if (!Flush()) return traits_type::eof();
  if (!traits_type::eq_int_type(c, traits_type::eof())) {
    *pptr() = traits_type::to_char_type(c);
    pbump(1);
  }
  return traits_type::not_eof(c);
}

int FinishStandardOutput(int code, StandardOutput& out, std::ostream& err) {
  if (out.Flush()) return code;
  if (code != kExitOk && code != kExitCheckFailed) return code;  // already failed, with its own line
  err << "vsplan: standard output: write failed: " << std::strerror(out.error()) << '\n';
  return kExitIoError;
}

int RunCli(int argc, char** argv, std::ostream& out, std::ostream& err) {
  CLI::App app{"vsplan: path planning for robust image-based visual servoing"};
  CliArgs a;
  Commands c;
  DefineGlobal(&app, &a);
  c.list = DefineList(&app, &a);
  c.run = DefineRun(&app, &a);
  DefineBench(&app, &a, &c);
  c.generate = DefineGenerate(&app, &a);
  c.conformance = DefineConformance(&app, &a);

  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--version") {  // before the subcommand check: `vsplan --version` alone
      out << VersionText();
      return kExitOk;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) {  // --help (of the subcommand given, if any)
      out << HelpOf(app);
      return kExitOk;
    }
    Fail(err, e.what());
    return kExitBadInput;
  }
  LogLevel log_level = LogLevel::kInfo;
  if (!LogLevelOf(a, &log_level, err)) return kExitBadInput;
  const LogSinkScope log_scope(&err, log_level);

  Registry registry = MakeBuiltinRegistry();  // built once, the plugins' planners added, passed down
  const std::vector<std::string> builtin_names = registry.Names();  // before any plugin's (not a second registry)
  for (const auto& path : a.plugins) {
    std::string why;
    if (!LoadPlugin(path, &registry, &why)) {
      Fail(err, why);
      return kExitBadInput;
    }
  }
  if (c.list->parsed()) return RunList(a, registry, out);
  if (c.bench->parsed()) return RunBenchCommand(a, c, registry, out, err);
  if (c.generate->parsed()) return RunGenerate(a, out, err);
  if (c.conformance->parsed()) return RunConformance(a, registry, builtin_names, out, err);
  return RunRun(a, registry, out, err);
}

}  // namespace vsplan
