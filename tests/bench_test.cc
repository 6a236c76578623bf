// `vsplan bench`, `vsplan bench merge` and `vsplan generate` as a user meets them (docs/bench.md): shards merge
// into the unsharded run, a run killed with SIGKILL resumes to the uninterrupted result, --jobs does not change
// the rows, a generated case reruns alone, ompl.log loads, bad suites fail with one line.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/LU>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "bench/generate.h"
#include "bench/output_dir.h"
#include "bench/stats.h"
#include "bench/suite.h"
#include "bench/tables.h"
#include "core/limits.h"
#include "core/log.h"
#include "core/metrics.h"
#include "core/planner.h"
#include "core/scenario.h"
#include "pipeline/run.h"
#include "planners/potential_field/potential_field.h"
#include "test_util.h"

namespace vsplan {
namespace {

namespace fs = std::filesystem;
using testing_util::SourcePath;

struct Result {
  int code;
  std::string out, err;
};

std::string Slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) v.push_back(line);
  return v;
}

using Table = std::vector<std::vector<std::string>>;

Table ReadCsv(const fs::path& p) {
  Table t;
  for (const auto& line : Lines(Slurp(p))) {
    std::vector<std::string> cells;
    EXPECT_TRUE(CsvSplit(line, &cells)) << p << ": " << line;
    t.push_back(cells);
  }
  return t;
}

// The CSV without its timing columns (runs.csv: plan_time_ms, sim_time_ms; summary.csv: their statistics).
Table WithoutTiming(Table t) {
  if (t.empty()) return t;
  std::vector<bool> drop(t[0].size(), false);
  for (size_t c = 0; c < t[0].size(); ++c) {
    const std::string& h = t[0][c];
    // A statistic of a timing column (summary.csv's M_median, paired.csv's M_median_a, ...) is timing too.
    bool timing = IsTimingColumn(h);
    for (const auto& kv : RunSummary().Columns()) {
      if (IsTimingColumn(kv.first) && h.rfind(kv.first + "_", 0) == 0) timing = true;
    }
    drop[c] = timing;
  }
  for (auto& row : t) {
    std::vector<std::string> kept;
    for (size_t c = 0; c < row.size(); ++c) {
      if (c >= drop.size() || !drop[c]) kept.push_back(row[c]);
    }
    row = kept;
  }
  return t;
}

// manifest.json without what describes the invocation rather than the results.
std::string NormaliseManifest(const std::string& text) {
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(text, nullptr, false);
  EXPECT_TRUE(j.is_object()) << text;
  if (!j.is_object()) return text;
  // git_revision: another engineer may commit between two runs of one test.
  for (const char* k : {"shard", "merged_from", "jobs", "started_utc", "wall_time_s", "git_revision"}) j.erase(k);
  return j.dump(2);
}

// The last column of table.md / table.tex is the median plan time.
std::string WithoutLastColumn(const std::string& text, bool tex) {
  std::string o;
  const std::regex md(R"(\| [^|]* \|$)"), latex(R"( & [^&]* \\\\$)");
  for (const auto& line : Lines(text)) {
    if (!tex && line.rfind("| ", 0) == 0) {
      o += std::regex_replace(line, md, "|") + "\n";
    } else if (tex && line.find(" & ") != std::string::npos) {
      o += std::regex_replace(line, latex, " \\\\") + "\n";
    } else {
      o += line + "\n";
    }
  }
  return o;
}

// A parser of OMPL's benchmark log (the format ompl_benchmark_statistics.py reads), strict about every line.
struct OmplLog {
  std::string experiment;
  std::vector<std::string> planners;
  std::vector<std::vector<std::string>> properties;    // per planner: "name TYPE"
  std::vector<std::vector<std::vector<std::string>>> runs;  // per planner, per run: values
  std::string normalised;  // the text with the timing values, the date and the total time blanked
};

::testing::AssertionResult ParseOmplLog(const std::string& text, OmplLog* log) {
  const std::vector<std::string> L = Lines(text);
  size_t i = 0;
  auto next = [&](std::string* line) {
    if (i >= L.size()) return false;
    *line = L[i++];
    return true;
  };
  auto fail = [&](const std::string& what) {
    return ::testing::AssertionFailure() << "ompl.log line " << i << ": " << what << " ('" << (i ? L[i - 1] : "")
                                         << "')";
  };
  auto ends = [](const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  std::string line;
  std::ostringstream norm;
  if (!next(&line) || line.find(" version ") == std::string::npos) return fail("expected 'LIB version X'");
  norm << line << "\n";
  if (!next(&line) || line.rfind("Experiment ", 0) != 0) return fail("expected 'Experiment NAME'");
  log->experiment = line.substr(11);
  norm << line << "\n";
  if (!next(&line) || !ends(line, " experiment properties")) return fail("expected 'N experiment properties'");
  norm << line << "\n";
  for (int k = std::atoi(line.c_str()); k > 0; --k) {
    if (!next(&line) || line.find(" = ") == std::string::npos) return fail("expected 'name TYPE = value'");
    norm << line << "\n";
  }
  if (!next(&line) || line.rfind("Running on ", 0) != 0) return fail("expected 'Running on HOST'");
  norm << line << "\n";
  if (!next(&line) || line.rfind("Starting at ", 0) != 0) return fail("expected 'Starting at DATE'");
  norm << "Starting at (date)\n";
  for (int block = 0; block < 2; ++block) {  // setup, then cpu info
    if (!next(&line) || line != "<<<|") return fail("expected '<<<|'");
    norm << line << "\n";
    while (next(&line) && line != "|>>>") norm << line << "\n";
    if (line != "|>>>") return fail("expected '|>>>'");
    norm << line << "\n";
  }
  for (const char* suffix : {" is the random seed", " seconds per run", " MB per run", " runs per planner"}) {
    if (!next(&line) || !ends(line, suffix)) return fail(std::string("expected 'X") + suffix + "'");
    norm << line << "\n";
  }
  if (!next(&line) || !ends(line, " seconds spent to collect the data")) return fail("expected the total time");
  norm << "(total time)\n";
  if (!next(&line) || line.find(" enum type") == std::string::npos) return fail("expected 'N enum types'");
  norm << line << "\n";
  for (int k = std::atoi(line.c_str()); k > 0; --k) {
    if (!next(&line) || line.find('|') == std::string::npos) return fail("expected 'name|value|...'");
    norm << line << "\n";
  }
  if (!next(&line) || !ends(line, " planners")) return fail("expected 'N planners'");
  norm << line << "\n";
  const int n_planners = std::atoi(line.c_str());
  for (int p = 0; p < n_planners; ++p) {
    if (!next(&line) || line.empty()) return fail("expected a planner name");
    log->planners.push_back(line);
    norm << line << "\n";
    if (!next(&line) || !ends(line, " common properties")) return fail("expected 'N common properties'");
    norm << line << "\n";
    for (int k = std::atoi(line.c_str()); k > 0; --k) {
      if (!next(&line)) return fail("expected a common property");
      norm << line << "\n";
    }
    if (!next(&line) || !ends(line, " properties for each run")) return fail("expected 'N properties for each run'");
    norm << line << "\n";
    std::vector<std::string> props;
    std::set<size_t> timing;
    for (int k = std::atoi(line.c_str()); k > 0; --k) {
      if (!next(&line)) return fail("expected 'name TYPE'");
      const auto sp = line.rfind(' ');
      const std::string type = sp == std::string::npos ? "" : line.substr(sp + 1);
      if (type != "REAL" && type != "INTEGER" && type != "BOOLEAN" && type != "ENUM") return fail("bad type");
      const std::string name = line.substr(0, sp);
      if (name == "time" || IsTimingColumn(name)) timing.insert(props.size());
      props.push_back(line);
      norm << line << "\n";
    }
    log->properties.push_back(props);
    if (!next(&line) || !ends(line, " runs")) return fail("expected 'N runs'");
    norm << line << "\n";
    std::vector<std::vector<std::string>> runs;
    for (int r = std::atoi(line.c_str()); r > 0; --r) {
      if (!next(&line) || !ends(line, "; ")) return fail("expected a run line ending with '; '");
      std::vector<std::string> values;
      size_t at = 0;
      while (at < line.size()) {
        const size_t semi = line.find("; ", at);
        values.push_back(line.substr(at, semi - at));
        at = semi + 2;
      }
      if (values.size() != props.size()) return fail("expected " + std::to_string(props.size()) + " values");
      for (size_t k = 0; k < values.size(); ++k) {
        const std::string& v = values[k];
        const std::string type = props[k].substr(props[k].rfind(' ') + 1);
        char* e = nullptr;
        if (!v.empty()) std::strtod(v.c_str(), &e);
        if (!v.empty() && *e != '\0') return fail("value '" + v + "' of " + props[k] + " is not a number");
        if (type == "BOOLEAN" && v != "0" && v != "1") return fail("BOOLEAN value '" + v + "'");
        norm << (timing.count(k) ? std::string("(time)") : v) << "; ";
      }
      norm << "\n";
      runs.push_back(values);
    }
    log->runs.push_back(runs);
    if (!next(&line) || line != ".") return fail("expected '.' after the runs");
    norm << line << "\n";
  }
  if (i != L.size()) return fail("unexpected text after the last planner");
  log->normalised = norm.str();
  return ::testing::AssertionSuccess();
}

std::string FindOnPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "/usr/bin:/bin");
  std::string d;
  while (std::getline(ss, d, ':')) {
    const fs::path p = fs::path(d) / name;
    if (::access(p.c_str(), X_OK) == 0) return p.string();
  }
  return "";
}

// The ompl_GROUP.log files of a bench folder, sorted.
std::vector<fs::path> OmplLogs(const fs::path& dir) {
  std::vector<fs::path> v;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("ompl_", 0) == 0 && n.size() > 4 && n.compare(n.size() - 4, 4, ".log") == 0) v.push_back(e.path());
  }
  std::sort(v.begin(), v.end());
  return v;
}

class Bench : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("vsplan_bench_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }

  Result Vsplan(const std::string& args) {
    const std::string cmd = std::string(VSPLAN_BINARY) + " " + args + " > " + (dir_ / "stdout").string() + " 2> " +
                            (dir_ / "stderr").string();
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, Slurp(dir_ / "stdout"), Slurp(dir_ / "stderr")};
  }

  fs::path Write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }

  // The smoke suite's two paper scenarios plus a small generated family, two planners, two variants, two
  // repetitions: 64 cases.
  fs::path MixedSuite(int family_count = 6, int repetitions = 2) {
    return Write("mixed.yaml", "name: mixed\nseed: 5\nrepetitions: " + std::to_string(repetitions) +
                                   "\nscenarios:\n"
                                   "  - file: " + SourcePath("bench/scenarios/paper/known_planar.yaml") + "\n"
                                   "  - file: " + SourcePath("bench/scenarios/paper/joint_limits.yaml") + "\n"
                                   "  - family: random_displacement\n    count: " + std::to_string(family_count) +
                                   "\n    seed: 7\n    translation_m: 0.25\n"
                                   "planners:\n  - name: potential_field\n  - name: ibvs_classic\n"
                                   "variants:\n  - name: nominal\n  - name: err10\n"
                                   "    set: {estimated_camera.error_percent: 10, noise.sigma_px: 0.3}\n");
  }

  fs::path RunSuite(const fs::path& suite, const std::string& out, const std::string& extra) {
    const fs::path o = dir_ / out;
    const Result r = Vsplan("bench " + suite.string() + " --out " + o.string() + " " + extra);
    EXPECT_EQ(r.code, 0) << r.err;
    return o;
  }

  void ExpectSameResults(const fs::path& a, const fs::path& b) {
    for (const char* f : {"runs.csv", "summary.csv", "paired.csv"}) {
      const Table ta = WithoutTiming(ReadCsv(a / f)), tb = WithoutTiming(ReadCsv(b / f));
      EXPECT_GT(ta.size(), 1u) << a / f;
      EXPECT_EQ(ta, tb) << f;
    }
    EXPECT_EQ(WithoutLastColumn(Slurp(a / "table.md"), false), WithoutLastColumn(Slurp(b / "table.md"), false));
    EXPECT_EQ(WithoutLastColumn(Slurp(a / "table.tex"), true), WithoutLastColumn(Slurp(b / "table.tex"), true));
    EXPECT_EQ(NormaliseManifest(Slurp(a / "manifest.json")), NormaliseManifest(Slurp(b / "manifest.json")));
    const std::vector<fs::path> logs_a = OmplLogs(a), logs_b = OmplLogs(b);
    ASSERT_EQ(logs_a.size(), logs_b.size());
    EXPECT_FALSE(logs_a.empty());
    for (size_t i = 0; i < logs_a.size(); ++i) {
      EXPECT_EQ(logs_a[i].filename(), logs_b[i].filename());
      OmplLog la, lb;
      ASSERT_TRUE(ParseOmplLog(Slurp(logs_a[i]), &la));
      ASSERT_TRUE(ParseOmplLog(Slurp(logs_b[i]), &lb));
      EXPECT_EQ(la.normalised, lb.normalised);
    }
    EXPECT_EQ(Slurp(a / "suite.yaml"), Slurp(b / "suite.yaml"));
  }

  fs::path dir_;
};

std::vector<std::string> CaseIds(const fs::path& runs) {
  std::vector<std::string> ids;
  const Table t = ReadCsv(runs);
  for (size_t r = 1; r < t.size(); ++r) ids.push_back(t[r][0]);
  return ids;
}

// ---- The statistics of the tables (bench/stats.h) against values computed by hand or published ----

// The metric columns, their MetricSpec table and docs/metrics.md agree.
TEST(MetricSpecs, CoverEveryColumnAndEveryColumnIsDocumented) {
  std::vector<std::string> columns, specs;
  for (const auto& kv : RunSummary().Columns()) columns.push_back(kv.first);
  for (const auto& m : MetricSpecs()) specs.push_back(m.name);
  EXPECT_EQ(columns, specs);
  std::ifstream in(SourcePath("docs/metrics.md"));
  std::stringstream doc;
  doc << in.rdbuf();
  for (const auto& c : columns) {
    EXPECT_NE(doc.str().find("| `" + c + "` |"), std::string::npos) << c << " is not in docs/metrics.md's table";
  }
}

// The harness times Solve itself, in CPU time, and flags a planner that overruns planner.max_time_s by more
// than max(10 ms, 5 %): a stand-in planner that burns 60 ms of CPU on a 1 ms budget, and one that returns at once.
class CpuBurner final : public Planner {
 public:
  explicit CpuBurner(double burn_ms) : burn_ms_(burn_ms) {}
  std::string name() const override { return "cpu_burner"; }
  PlanResult Solve(const PlanningProblem&, const Termination&) override {
    timespec t0{}, t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t0);
    volatile double x = 0.0;
    do {
      for (int i = 0; i < 1000; ++i) x = x + std::sqrt(static_cast<double>(i));
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    } while (1e3 * (t.tv_sec - t0.tv_sec) + 1e-6 * (t.tv_nsec - t0.tv_nsec) < burn_ms_);
    PlanResult r;
    r.status = Status::kPlanningFailed;
    r.message = "stand-in";
    r.plan_time_ms = 0.0;  // what the planner says of itself is not what the harness reports
    return r;
  }

 private:
  double burn_ms_;
};

TEST(Budget, AnOverrunIsFlaggedInCpuTimeMeasuredByTheHarness) {
  Registry registry;
  for (const auto& [name, ms] : {std::pair<const char*, double>{"burn60", 60.0}, {"burn0", 0.0}}) {
    const double burn = ms;
    ASSERT_TRUE(registry.Add(PlannerSpec(name, "test", {}, [burn](const Options&, std::string*) {
      return std::unique_ptr<Planner>(new CpuBurner(burn));
    })));
  }
  Scenario sc;
  std::string error;
  ASSERT_TRUE(LoadScenario(SourcePath("bench/scenarios/paper/known_planar.yaml"), {"planner.max_time_s=0.001"}, &sc,
                           &error))
      << error;
  RunOutput slow, fast;
  ASSERT_TRUE(RunScenario(sc, registry, "burn60", &slow, &error)) << error;
  ASSERT_TRUE(RunScenario(sc, registry, "burn0", &fast, &error)) << error;
  EXPECT_GE(slow.summary.plan_cpu_ms, 60.0);
  EXPECT_GE(slow.summary.plan_time_ms, slow.summary.plan_cpu_ms * 0.99);  // wall >= CPU for one thread
  EXPECT_EQ(slow.summary.over_budget, 1);
  EXPECT_EQ(fast.summary.over_budget, 0);
  EXPECT_LT(fast.summary.plan_cpu_ms, slow.summary.plan_cpu_ms);
}

TEST(Stats, WilsonIntervalMatchesPublishedValues) {
  // Newcombe, Statistics in Medicine 17 (1998), Table I, method 3 (Wilson score, no continuity correction).
  const Interval a = WilsonInterval(81, 263), b = WilsonInterval(15, 148);
  EXPECT_NEAR(a.lo, 0.2553, 5e-5);
  EXPECT_NEAR(a.hi, 0.3662, 5e-5);
  EXPECT_NEAR(b.lo, 0.0624, 5e-5);
  EXPECT_NEAR(b.hi, 0.1605, 5e-5);
  // The ends: 0 of n and n of n are exact at 0 and 1; 0 of 10 has the upper bound z^2 / (n + z^2).
  const double z2 = 1.959963984540054 * 1.959963984540054;
  EXPECT_EQ(WilsonInterval(0, 10).lo, 0.0);
  EXPECT_NEAR(WilsonInterval(0, 10).hi, z2 / (10 + z2), 1e-12);
  EXPECT_EQ(WilsonInterval(10, 10).hi, 1.0);
  EXPECT_NEAR(WilsonInterval(10, 10).lo, 1.0 - z2 / (10 + z2), 1e-12);
  EXPECT_NEAR(WilsonInterval(5, 10).lo, 0.2366, 5e-5);
  // No runs: no information.
  EXPECT_EQ(WilsonInterval(0, 0).lo, 0.0);
  EXPECT_EQ(WilsonInterval(0, 0).hi, 1.0);
}

TEST(Stats, PerformanceProfileOfAHandMadeExample) {
  // 4 problems x 3 planners (A, B, C); kFailed: the planner failed on the problem.
  const std::vector<std::vector<double>> cost = {
      {1, 2, 4}, {3, 1, kFailed}, {kFailed, kFailed, 5}, {2, 2, 1}};
  // Ratios to the best per problem: A 1, 3, inf, 2; B 2, 1, inf, 2; C 4, inf, 1, 1.
  const auto p = PerformanceProfiles(cost);
  ASSERT_EQ(p.size(), 3u);
  auto steps = [](const std::vector<ProfileStep>& v) {
    std::vector<std::pair<double, double>> o;
    for (const auto& s : v) o.emplace_back(s.tau, s.rho);
    return o;
  };
  using V = std::vector<std::pair<double, double>>;
  EXPECT_EQ(steps(p[0]), (V{{1, 0.25}, {2, 0.5}, {3, 0.75}}));
  EXPECT_EQ(steps(p[1]), (V{{1, 0.25}, {2, 0.75}}));
  EXPECT_EQ(steps(p[2]), (V{{1, 0.5}, {4, 0.75}}));
  // A problem nobody solved counts against everybody; a planner that never succeeds stays at 0.
  const auto q = PerformanceProfiles({{kFailed, kFailed}, {2, kFailed}});
  EXPECT_EQ(steps(q[0]), (V{{1, 0.5}}));
  EXPECT_EQ(steps(q[1]), (V{{1, 0.0}}));
  EXPECT_TRUE(std::isnan(Quantile({}, 0.5)));
  EXPECT_EQ(Quantile({1, 2, 3, 4}, 0.25), 1.75);  // R's type 7
}

// One check of every plan: a plan that leaves the image is not a plan success, whichever planner made it.
TEST_F(Bench, APlanLeavingTheImageIsNotAPlanSuccessForAnyPlanner) {
  const fs::path suite = Write("check.yaml", "name: check\nscenarios:\n  - file: " +
                                                 SourcePath("bench/scenarios/paper/known_planar.yaml") +
                                                 "\nplanners:\n  - name: straight_line\n  - name: potential_field\n"
                                                 "  - name: image_line\n  - name: ibvs_classic\n");
  const fs::path out = RunSuite(suite, "check", "--jobs 2");
  const Table runs = ReadCsv(out / "runs.csv");
  const auto& h = runs[0];
  const auto col = [&](const std::string& n) { return std::find(h.begin(), h.end(), n) - h.begin(); };
  std::map<std::string, std::string> check, margin;
  for (size_t r = 1; r < runs.size(); ++r) {
    check[runs[r][col("planner")]] = runs[r][col("plan_check")];
    margin[runs[r][col("planner")]] = runs[r][col("planned_min_margin_px")];
    EXPECT_EQ(runs[r][col("plan_status")], "success") << runs[r][0];
  }
  // straight_line's plan of known_planar leaves the image by more than 100 px (the paper's Fig. 3 point).
  EXPECT_EQ(check["straight_line"], "leaves_image");
  EXPECT_LT(std::stod(margin["straight_line"]), -100.0);
  EXPECT_EQ(check["potential_field"], "ok");
  EXPECT_EQ(check["ibvs_classic"], "none");  // no predicted path to check
  const Table sum = ReadCsv(out / "summary.csv");
  const auto& sh = sum[0];
  const auto scol = [&](const std::string& n) { return std::find(sh.begin(), sh.end(), n) - sh.begin(); };
  for (size_t r = 1; r < sum.size(); ++r) {
    const std::string p = sum[r][scol("planner")];
    const double rate = std::stod(sum[r][scol("plan_success_rate")]);
    EXPECT_EQ(rate, check[p] == "leaves_image" ? 0.0 : 1.0) << p;
  }
}

// Repetitions are independent runs of a randomised planner (a new stream per case), and the same runs whatever
// --jobs; a deterministic planner repeats itself exactly.
TEST_F(Bench, RepetitionsReseedRandomisedPlannersOnly) {
  const fs::path suite = Write("reps.yaml", "name: reps\nseed: 3\nrepetitions: 3\nscenarios:\n  - file: " +
                                                SourcePath("bench/scenarios/paper/known_planar.yaml") +
                                                "\nplanners:\n  - name: ompl_rrtconnect\n  - name: potential_field\n");
  const fs::path one = RunSuite(suite, "j1", "--jobs 1"), two = RunSuite(suite, "j2", "--jobs 2");
  EXPECT_EQ(WithoutTiming(ReadCsv(one / "runs.csv")), WithoutTiming(ReadCsv(two / "runs.csv")));
  const Table t = ReadCsv(two / "runs.csv");
  const auto& h = t[0];
  const auto col = [&](const std::string& n) { return std::find(h.begin(), h.end(), n) - h.begin(); };
  std::map<std::string, std::set<std::string>> lengths, seeds, noise;
  for (size_t r = 1; r < t.size(); ++r) {
    const std::string p = t[r][col("planner")];
    EXPECT_EQ(t[r][col("status")], "success") << t[r][0] << ": " << t[r].back();
    lengths[p].insert(t[r][col("camera_path_length_m")]);
    seeds[p].insert(t[r][col("seed")]);
    noise[p].insert(t[r][col("noise_seed")]);
  }
  EXPECT_EQ(lengths["ompl_rrtconnect"].size(), 3u) << "three repetitions, three different paths";
  EXPECT_EQ(lengths["potential_field"].size(), 1u) << "a deterministic planner repeats itself";
  EXPECT_EQ(seeds["ompl_rrtconnect"].size(), 3u);
  // The noise seed of a repetition is shared by the planners (common random numbers), the case seed is not.
  EXPECT_EQ(noise["ompl_rrtconnect"], noise["potential_field"]);
  EXPECT_EQ(noise["potential_field"].size(), 3u);
  for (const auto& s : seeds["ompl_rrtconnect"]) EXPECT_EQ(seeds["potential_field"].count(s), 0u) << s;
}

// A variant grid: one variant per combination, named after its values, with the overrides in file order.
TEST_F(Bench, VariantGridsExpandToTheirCartesianProduct) {
  const fs::path suite = Write("vg.yaml", "name: vg\nscenarios:\n  - file: " +
                                              SourcePath("bench/scenarios/paper/known_planar.yaml") +
                                              "\nplanners:\n  - name: ibvs_classic\nvariants:\n  - name: nominal\n"
                                              "  - name: s\n    set: {noise.sigma_px: 0.5}\n    grid:\n"
                                              "      estimated_camera.error_percent: [0, 20, 40]\n"
                                              "      disturbances.latency_periods: [0, 2]\n");
  Suite s;
  std::string error;
  ASSERT_TRUE(LoadSuite(suite.string(), BuiltinRegistry(), &s, &error)) << error;
  ASSERT_EQ(s.variants.size(), 7u);  // nominal + 3 x 2
  EXPECT_EQ(s.variants[1].name, "s.error_percent+0.latency_periods+0");
  EXPECT_EQ(s.variants[2].name, "s.error_percent+0.latency_periods+2");
  EXPECT_EQ(s.variants[6].name, "s.error_percent+40.latency_periods+2");
  EXPECT_EQ(s.variants[6].overrides, (std::vector<std::string>{"noise.sigma_px=0.5", "estimated_camera.error_percent=40",
                                                                "disturbances.latency_periods=2"}));
  EXPECT_EQ(CaseCount(s), 7);
  const fs::path out = RunSuite(suite, "vg", "--jobs 2");
  EXPECT_EQ(CaseIds(out / "runs.csv").size(), 7u);
  // A grid key the scenario does not have is refused before anything runs, naming the variant.
  const fs::path bad = Write("vgbad.yaml", "name: vgbad\nscenarios:\n  - file: " +
                                               SourcePath("bench/scenarios/paper/known_planar.yaml") +
                                               "\nplanners:\n  - name: ibvs_classic\nvariants:\n  - name: s\n"
                                               "    grid: {noise.sigma_pix: [0, 1]}\n");
  const Result r = Vsplan("bench " + bad.string() + " --out " + (dir_ / "vgbad").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("sigma_pix"), std::string::npos) << r.err;
}

// A deterministic budget reaches OMPL: planner.max_iterations bounds the planner's iterations, the same plan
// for the same seed whatever the load (a suite's max_iterations sets it for every case).
TEST_F(Bench, IterationBudgetBoundsOmplDeterministically) {
  const fs::path suite = Write("it.yaml", "name: it\nseed: 2\nrepetitions: 2\nmax_iterations: 200\nscenarios:\n  - file: " +
                                              SourcePath("bench/scenarios/paper/known_planar.yaml") +
                                              "\nplanners:\n  - name: ompl_rrtconnect\n");
  const fs::path a = RunSuite(suite, "a", "--jobs 1"), b = RunSuite(suite, "b", "--jobs 2");
  EXPECT_EQ(WithoutTiming(ReadCsv(a / "runs.csv")), WithoutTiming(ReadCsv(b / "runs.csv")));
  EXPECT_NE(Slurp(a / "table.md").find("Budget: deterministic, every planner got planner.max_iterations = 200"),
            std::string::npos);
  const Result tiny = Vsplan("run " + SourcePath("bench/scenarios/paper/known_planar.yaml") +
                             " --planner ompl_rrtconnect --set planner.max_iterations=2 --out " + (dir_ / "t").string());
  ASSERT_EQ(tiny.code, 0) << tiny.err;
  EXPECT_NE(tiny.out.find("not_converged"), std::string::npos) << tiny.out;
}

TEST_F(Bench, RunsCsvColumnsAndOrder) {
  const fs::path out = RunSuite(SourcePath("bench/suites/smoke.yaml"), "smoke", "--jobs 2");
  const Table t = ReadCsv(out / "runs.csv");
  ASSERT_EQ(t.size(), 5u);  // 2 scenarios x 2 planners
  EXPECT_EQ(t[0], RunsHeader());
  const std::vector<std::string> fixed = {"case_id", "suite",   "scenario_group", "scenario", "planner",
                                          "options", "variant", "repetition",     "seed",     "noise_seed"};
  EXPECT_TRUE(std::equal(fixed.begin(), fixed.end(), t[0].begin()));
  EXPECT_EQ(t[1][0], "000000-known_planar-potential_field-nominal-r0");
  EXPECT_EQ(t[4][0], "000003-joint_limits-ibvs_classic-nominal-r0");
  const std::vector<std::string> ids = CaseIds(out / "runs.csv");
  EXPECT_TRUE(std::is_sorted(ids.begin(), ids.end()));
  for (const char* f : {"summary.csv", "table.md", "table.tex", "paired.csv", "profiles.csv", "anytime.csv",
                        "manifest.json", "ompl_known_planar.log", "ompl_joint_limits.log", "suite.yaml"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  const std::string tex = Slurp(out / "table.tex");
  for (const char* s : {"\\toprule", "\\midrule", "\\bottomrule", "potential\\_field", "Success (\\%)"}) {
    EXPECT_NE(tex.find(s), std::string::npos) << s;
  }
  const nlohmann::json manifest = nlohmann::json::parse(Slurp(out / "manifest.json"), nullptr, false);
  ASSERT_TRUE(manifest.is_object());
  for (const char* k : {"git_revision", "build_type", "compiler", "cpu_model", "hardware_concurrency", "seeds",
                        "cases_hash"}) {
    EXPECT_TRUE(manifest.contains(k)) << k;
  }
  EXPECT_TRUE(manifest["libraries"].contains("eigen"));
  EXPECT_EQ(manifest["suite_text"].get<std::string>().rfind("# A few", 0), 0u);
  // An existing runs.csv is never overwritten without --resume.
  const Result again = Vsplan("bench " + SourcePath("bench/suites/smoke.yaml") + " --out " + out.string());
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.err.find("--resume"), std::string::npos) << again.err;
}

TEST_F(Bench, ShardsMergeIntoTheUnshardedRun) {
  const fs::path suite = MixedSuite();
  const fs::path whole = RunSuite(suite, "whole", "--jobs 2");
  std::vector<std::string> shard_dirs;
  std::set<std::string> seen;
  for (int i = 1; i <= 3; ++i) {
    const fs::path d = RunSuite(suite, "shard" + std::to_string(i), "--jobs 1 --shard " + std::to_string(i) + "/3");
    for (const auto& id : CaseIds(d / "runs.csv")) {
      EXPECT_EQ(std::atol(id.c_str()) % 3, i - 1) << id;
      EXPECT_TRUE(seen.insert(id).second) << id;
    }
    shard_dirs.push_back(d.string());
  }
  EXPECT_EQ(seen.size(), 64u);
  const fs::path merged = dir_ / "merged";
  const Result r = Vsplan("bench merge --out " + merged.string() + " " + shard_dirs[0] + " " + shard_dirs[1] + " " +
                          shard_dirs[2]);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(CaseIds(merged / "runs.csv"), CaseIds(whole / "runs.csv"));
  ExpectSameResults(whole, merged);

  // A case id in two shards is an error, and nothing is written.
  const fs::path twice = dir_ / "twice";
  const Result dup = Vsplan("bench merge --out " + twice.string() + " " + shard_dirs[0] + " " + shard_dirs[0]);
  EXPECT_EQ(dup.code, 2);
  EXPECT_NE(dup.err.find("is in both"), std::string::npos) << dup.err;
  EXPECT_EQ(std::count(dup.err.begin(), dup.err.end(), '\n'), 1) << dup.err;
  EXPECT_FALSE(fs::exists(twice));
}

TEST_F(Bench, JobsDoNotChangeTheRows) {
  for (const fs::path& suite : {fs::path(SourcePath("bench/suites/smoke.yaml")), MixedSuite()}) {
    const std::string stem = suite.stem().string();
    const fs::path one = RunSuite(suite, stem + "_j1", "--jobs 1");
    const fs::path two = RunSuite(suite, stem + "_j2", "--jobs 2");
    ExpectSameResults(one, two);
  }
}

// fork + exec of `vsplan bench`, killed with SIGKILL once `rows` rows are in runs.csv.
bool RunAndKill(const std::vector<std::string>& args, const fs::path& runs, int rows, const fs::path& log,
                std::string* why) {
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(VSPLAN_BINARY));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::execv(VSPLAN_BINARY, argv.data());
    ::_exit(127);
  }
  // Polls 1 ms apart, at most 60,000 of them (at least a minute): a bound on a hung child, not on its speed.
  for (int poll = 0; poll < 60000; ++poll) {
    const std::string text = Slurp(runs);
    if (std::count(text.begin(), text.end(), '\n') >= rows + 1) break;
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      *why = "vsplan bench ended before it could be killed";
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (!(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)) {
    *why = "vsplan bench was not killed (it had finished)";
    return false;
  }
  return true;
}

TEST_F(Bench, KilledRunResumesToTheUninterruptedResult) {
  // 2 paper scenarios + 40 generated ones, x 2 planners x 2 variants x 3 repetitions = 504 cases.
  const fs::path suite = MixedSuite(40, 3);
  const fs::path killed = dir_ / "killed";
  std::string why;
  ASSERT_TRUE(RunAndKill({"bench", suite.string(), "--out", killed.string(), "--jobs", "1"}, killed / "runs.csv", 20,
                         dir_ / "killed.log", &why))
      << why;
  const std::vector<std::string> before = CaseIds(killed / "runs.csv");
  EXPECT_GE(before.size(), 20u);
  EXPECT_LT(before.size(), 504u);
  EXPECT_FALSE(fs::exists(killed / "summary.csv"));  // the derived files are written at the end only
  // A write cut in the middle leaves a partial last line: --resume drops it.
  { std::ofstream(killed / "runs.csv", std::ios::app) << "000503-partial-row,mixed,known_pl"; }

  const Result r = Vsplan("bench " + suite.string() + " --out " + killed.string() + " --jobs 2 --resume");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<std::string> after = CaseIds(killed / "runs.csv");
  EXPECT_EQ(after.size(), 504u);
  EXPECT_EQ(std::set<std::string>(after.begin(), after.end()).size(), after.size()) << "a duplicated case id";
  EXPECT_EQ(Slurp(killed / "runs.csv").find("partial-row"), std::string::npos);
  for (const auto& id : before) EXPECT_TRUE(std::binary_search(after.begin(), after.end(), id)) << id;

  const fs::path whole = RunSuite(suite, "whole", "--jobs 2");
  ExpectSameResults(whole, killed);

  // --resume of a complete run runs nothing and rewrites the same files.
  const Result again = Vsplan("bench " + suite.string() + " --out " + killed.string() + " --resume");
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.out.find("(0 run now"), std::string::npos) << again.out;
  ExpectSameResults(whole, killed);
}

// ---- Output folders: nothing of the user's is ever removed or mixed (docs/cli.md, "Output folders") ----

// A folder with a file of the user's in it: refused, untouched, nothing written into it.
TEST_F(Bench, RefusesAFolderItDidNotWrite) {
  const fs::path mine = dir_ / "mine";
  fs::create_directories(mine);
  std::ofstream(mine / "keep") << "precious\n";
  const Result r = Vsplan("bench " + SourcePath("bench/suites/smoke.yaml") + " --out " + mine.string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("not written by vsplan"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(mine)) names.push_back(e.path().filename().string());
  EXPECT_EQ(names, std::vector<std::string>{"keep"});
  EXPECT_EQ(Slurp(mine / "keep"), "precious\n");
}

TEST_F(Bench, RefusesTheCurrentFolderAndAFile) {
  std::ofstream(dir_ / "keep") << "x\n";
  const std::string cmd = "cd " + dir_.string() + " && " + VSPLAN_BINARY + " bench " +
                          SourcePath("bench/suites/smoke.yaml") + " --out . > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 2);
  EXPECT_TRUE(fs::exists(dir_ / "keep"));
  EXPECT_FALSE(fs::exists(dir_ / "runs.csv"));
  const Result f = Vsplan("bench " + SourcePath("bench/suites/smoke.yaml") + " --out " + (dir_ / "keep").string());
  EXPECT_EQ(f.code, 2) << f.err;
  EXPECT_EQ(Slurp(dir_ / "keep"), "x\n");
}

// A second process on a bench folder whose lock is held: one line naming the holder's pid, exit 2, no change.
TEST_F(Bench, ASecondProcessIsRefusedWhileTheFolderIsLocked) {
  const fs::path out = RunSuite(SourcePath("bench/suites/smoke.yaml"), "smoke", "--jobs 2");
  const std::string runs_before = Slurp(out / "runs.csv"), manifest_before = Slurp(out / "manifest.json");
  FolderLock holder;  // this test process plays the running `vsplan bench`
  std::string why;
  ASSERT_TRUE(holder.Acquire(out.string(), /*exclusive=*/true, &why)) << why;
  const Result r = Vsplan("bench " + SourcePath("bench/suites/smoke.yaml") + " --out " + out.string() + " --resume");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("in use by vsplan process " + std::to_string(::getpid())), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  // A merge reads its shards under a shared lock: a shard being written is refused too.
  const Result m = Vsplan("bench merge --out " + (dir_ / "merged").string() + " " + out.string());
  EXPECT_EQ(m.code, 2) << m.err;
  EXPECT_NE(m.err.find("in use by vsplan process"), std::string::npos) << m.err;
  EXPECT_FALSE(fs::exists(dir_ / "merged"));
  EXPECT_EQ(Slurp(out / "runs.csv"), runs_before);
  EXPECT_EQ(Slurp(out / "manifest.json"), manifest_before);
}

// Two real `vsplan bench --resume` processes on one folder at once: one of them is refused, and the folder holds
// every case once.
TEST_F(Bench, TwoConcurrentResumesDoNotDuplicateRows) {
  const fs::path suite = MixedSuite(40, 3);  // 504 cases: the first is still running when the second starts
  const fs::path out = dir_ / "shared";
  const std::string common = std::string(VSPLAN_BINARY) + " bench " + suite.string() + " --out " + out.string() +
                             " --jobs 1 --resume";
  // The second starts once the first has written rows (so it holds the lock, with hundreds of cases to go).
  const std::string runs = (out / "runs.csv").string();
  const std::string cmd = "(" + common + " > " + (dir_ / "a.log").string() + " 2>&1; echo $? > " +
                          (dir_ / "a.rc").string() + ") & for i in $(seq 3000); do [ -f " + runs +
                          " ] && [ $(wc -l < " + runs + ") -ge 3 ] && break; sleep 0.01; done; " + common + " > " +
                          (dir_ / "b.log").string() + " 2>&1; echo $? > " + (dir_ / "b.rc").string() + "; wait";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const int a = std::atoi(Slurp(dir_ / "a.rc").c_str()), b = std::atoi(Slurp(dir_ / "b.rc").c_str());
  EXPECT_EQ(a + b, 2) << "exactly one refused: " << a << " " << b << "\n" << Slurp(dir_ / "b.log");
  EXPECT_NE((a == 2 ? Slurp(dir_ / "a.log") : Slurp(dir_ / "b.log")).find("in use by vsplan process"),
            std::string::npos);
  const std::vector<std::string> ids = CaseIds(out / "runs.csv");
  EXPECT_EQ(ids.size(), 504u);
  EXPECT_EQ(std::set<std::string>(ids.begin(), ids.end()).size(), ids.size()) << "a duplicated case id";
}

// --resume after the suite changed (a variant edited): refused with what changed; runs.csv and suite.yaml kept.
TEST_F(Bench, ResumeOfChangedCasesIsRefused) {
  const fs::path suite = MixedSuite(2, 1);
  const fs::path out = RunSuite(suite, "mixed", "--jobs 2");
  const std::string runs_before = Slurp(out / "runs.csv"), suite_before = Slurp(out / "suite.yaml");
  std::string text = Slurp(suite);
  text.replace(text.find("error_percent: 10"), 17, "error_percent: 20");
  const fs::path edited = Write("mixed.yaml", text);
  const Result r = Vsplan("bench " + edited.string() + " --out " + out.string() + " --resume");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("variants item 2"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("error_percent=20"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(Slurp(out / "runs.csv"), runs_before);
  EXPECT_EQ(Slurp(out / "suite.yaml"), suite_before);
  // A scenario file's text is part of the cases too.
  const fs::path sc = Write("sc.yaml", Slurp(SourcePath("bench/scenarios/paper/known_planar.yaml")));
  const fs::path s2 = Write("s2.yaml", "name: s2\nscenarios:\n  - file: " + sc.string() +
                                           "\nplanners:\n  - name: ibvs_classic\n");
  const fs::path o2 = RunSuite(s2, "s2", "--jobs 1");
  std::ofstream(sc, std::ios::app) << "# an edit\n";
  const Result r2 = Vsplan("bench " + s2.string() + " --out " + o2.string() + " --resume");
  EXPECT_EQ(r2.code, 2) << r2.err;
  EXPECT_NE(r2.err.find("scenarios item 1"), std::string::npos) << r2.err;
}

TEST_F(Bench, MergeRefusesToReplaceAShardOrASuiteFolder) {
  const fs::path suite = MixedSuite(2, 1);
  const fs::path s1 = RunSuite(suite, "s1", "--jobs 1 --shard 1/2");
  const fs::path s2 = RunSuite(suite, "s2", "--jobs 1 --shard 2/2");
  const std::string s1_runs = Slurp(s1 / "runs.csv");
  // The old form `bench merge OUT SHARD...` (OUT positional) is an error now, not a silent replacement of s1.
  const Result old = Vsplan("bench merge " + s1.string() + " " + s2.string());
  EXPECT_EQ(old.code, 2) << old.err;
  EXPECT_EQ(Slurp(s1 / "runs.csv"), s1_runs);
  // --out one of the shards.
  const Result self = Vsplan("bench merge --out " + s1.string() + " " + s1.string() + " " + s2.string());
  EXPECT_EQ(self.code, 2) << self.err;
  EXPECT_NE(self.err.find("is also a shard folder"), std::string::npos) << self.err;
  // --out a suite folder: refused unless --force.
  const fs::path whole = RunSuite(suite, "whole", "--jobs 2");
  const Result onto = Vsplan("bench merge --out " + whole.string() + " " + s1.string() + " " + s2.string());
  EXPECT_EQ(onto.code, 2) << onto.err;
  EXPECT_NE(onto.err.find("--force"), std::string::npos) << onto.err;
  const Result forced =
      Vsplan("bench merge --force --out " + whole.string() + " " + s1.string() + " " + s2.string());
  EXPECT_EQ(forced.code, 0) << forced.err;
  // A previous merge output is replaced.
  const fs::path merged = dir_ / "merged";
  ASSERT_EQ(Vsplan("bench merge --out " + merged.string() + " " + s1.string() + " " + s2.string()).code, 0);
  const Result again = Vsplan("bench merge --out " + merged.string() + " " + s1.string() + " " + s2.string());
  EXPECT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(Slurp(s1 / "runs.csv"), s1_runs);
}

TEST_F(Bench, MergeWithAMissingShardFailsUnlessAllowedPartial) {
  const fs::path suite = MixedSuite(2, 1);
  const fs::path s1 = RunSuite(suite, "s1", "--jobs 1 --shard 1/2");
  const fs::path merged = dir_ / "merged";
  const Result r = Vsplan("bench merge --out " + merged.string() + " " + s1.string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("missing"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(merged));
  const Result p = Vsplan("bench merge --allow-partial --out " + merged.string() + " " + s1.string());
  EXPECT_EQ(p.code, 0) << p.err;
  EXPECT_NE(Slurp(merged / "table.md").find("**Partial**"), std::string::npos);
  const nlohmann::json m = nlohmann::json::parse(Slurp(merged / "manifest.json"));
  EXPECT_EQ(m["partial"], true);
}

// A suite of one case (known_planar x ibvs_classic): the smallest bench folder.
fs::path OneCaseSuite(const fs::path& dir) {
  const fs::path p = dir / "one.yaml";
  std::ofstream(p) << "name: one\nscenarios:\n  - file: " << SourcePath("bench/scenarios/paper/known_planar.yaml")
                   << "\nplanners:\n  - name: ibvs_classic\n";
  return p;
}

// Issue 25, finding 1: `--out nothere/..` resolves to the current folder, and `new/../..` to its parent; bench,
// merge and --slurm refuse them as such (they used to write into the folder, or replace it, for want of a
// check on the path written).
TEST_F(Bench, OutResolvingToTheCurrentFolderOrAParentIsRefused) {
  const fs::path x = dir_ / "x";
  fs::create_directories(x);
  std::ofstream(x / "table.md") << "my table\n";
  std::ofstream(x / "suite.yaml") << "my suite\n";
  const fs::path suite = OneCaseSuite(dir_);
  const fs::path shard = RunSuite(suite, "shard", "--jobs 1");
  const std::string s = suite.string();
  for (const std::string& args : std::vector<std::string>
       {"bench " + s + " --out nothere/..", "bench " + s + " --out nothere/../ --jobs 1", "bench " + s + " --out new/../..",
        "bench merge --out nothere/.. " + shard.string(), "bench merge --out new/../.. " + shard.string(),
        "bench " + s + " --out nothere/.. --slurm 2 --dry-run"}) {
    const std::string cmd = "cd " + x.string() + " && " + VSPLAN_BINARY + " " + args + " > " +
                            (dir_ / "stdout").string() + " 2> " + (dir_ / "stderr").string();
    const int status = std::system(cmd.c_str());
    EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 2) << args;
    const std::string err = Slurp(dir_ / "stderr");
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << args << ": " << err;
    EXPECT_NE(err.find("is the current folder or one of its parents"), std::string::npos) << args << ": " << err;
    ASSERT_TRUE(fs::exists(x)) << args;
    EXPECT_EQ(Slurp(x / "table.md"), "my table\n") << args;
    EXPECT_EQ(Slurp(x / "suite.yaml"), "my suite\n") << args;
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(x)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    EXPECT_EQ(names, (std::vector<std::string>{"suite.yaml", "table.md"})) << args;
    EXPECT_TRUE(fs::exists(shard / "runs.csv")) << args;
  }
  EXPECT_FALSE(fs::exists(dir_ / "x.slurm"));
}

// Issue 25, finding 7: a kill during the final sort left runs.csv.vsplan-tmp-PID (then runs.csv.tmp-PID) behind
// for good; --resume, holding the folder's lock, removes vsplan's temporaries. A user's file named like the old
// temporaries is not taken for one: the folder is refused and the file kept.
TEST_F(Bench, ResumeRemovesTheTemporariesOfAKilledRunAndNoUserFile) {
  const fs::path suite = OneCaseSuite(dir_);
  const fs::path out = RunSuite(suite, "o", "--jobs 1");
  const std::string runs_before = Slurp(out / "runs.csv");
  const std::vector<std::string> stale = {"runs.csv.vsplan-tmp-999999", "table.md.vsplan-tmp-4",
                                          "ompl_known_planar.log.vsplan-tmp-77", ".vsplan-output.vsplan-tmp-5"};
  for (const auto& n : stale) std::ofstream(out / n) << "partial";
  const Result r = Vsplan("bench " + suite.string() + " --out " + out.string() + " --resume");
  EXPECT_EQ(r.code, 0) << r.err;
  for (const auto& n : stale) EXPECT_FALSE(fs::exists(out / n)) << n;
  EXPECT_EQ(Slurp(out / "runs.csv"), runs_before);
  for (const auto& e : fs::directory_iterator(out)) {
    EXPECT_EQ(e.path().filename().string().find("tmp"), std::string::npos) << e.path();
  }
  std::ofstream(out / "runs.csv.tmp-mine") << "mine\n";
  const Result mine = Vsplan("bench " + suite.string() + " --out " + out.string() + " --resume");
  EXPECT_EQ(mine.code, 2) << mine.err;
  EXPECT_NE(mine.err.find("runs.csv.tmp-mine"), std::string::npos) << mine.err;
  EXPECT_EQ(Slurp(out / "runs.csv.tmp-mine"), "mine\n");
}

// Issue 25, finding 8: of two fresh `vsplan bench` on one folder, the one that finds the other's lock (and no
// marker yet) names that process, instead of calling the folder "not written by vsplan".
TEST_F(Bench, AFolderAnotherBenchIsCreatingNamesThatProcess) {
  const fs::path out = dir_ / "new";
  fs::create_directories(out);
  FolderLock holder;  // this test process plays the bench that just created the folder and locked it
  std::string why;
  ASSERT_TRUE(holder.Acquire(out.string(), /*exclusive=*/true, &why)) << why;
  const Result r = Vsplan("bench " + OneCaseSuite(dir_).string() + " --out " + out.string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("in use by vsplan process " + std::to_string(::getpid())), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(out)) names.push_back(e.path().filename().string());
  EXPECT_EQ(names, std::vector<std::string>{".vsplan-lock"});
}

// Issue 25, finding 8: a lock file that cannot be opened (a read-only folder; here, as the tests may run as
// root, a folder in the lock file's place) is an I/O error, exit 3 with the system's reason, not bad input.
TEST_F(Bench, ALockThatCannotBeOpenedIsAnIoError) {
  const fs::path suite = OneCaseSuite(dir_);
  const fs::path out = RunSuite(suite, "o", "--jobs 1");
  fs::remove(out / ".vsplan-lock");
  fs::create_directory(out / ".vsplan-lock");
  const Result r = Vsplan("bench " + suite.string() + " --out " + out.string() + " --resume");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find(".vsplan-lock: cannot open: Is a directory"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

// Issue 25, finding 3: every scenario file is a group with its own ompl_GROUP.log, and each log held the whole
// suite text: output quadratic in the suite. Each log now holds its own experiment only (the suite text is
// once in the folder, suite.yaml): no log of a suite of many files is larger than the log of that file alone.
TEST_F(Bench, OmplLogsAreLinearInTheNumberOfScenarioFiles) {
  const int n = 60;
  const std::string text = Slurp(SourcePath("bench/scenarios/paper/known_planar.yaml"));
  fs::create_directories(dir_ / "cases");
  std::string items;
  for (int i = 0; i < n; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "c%03d.yaml", i);
    std::ofstream(dir_ / "cases" / name) << text;
    items += "  - file: " + (dir_ / "cases" / name).string() + "\n";
  }
  const std::string planners = "planners:\n  - name: ibvs_classic\n";
  const fs::path many = Write("many.yaml", "name: many\nscenarios:\n" + items + planners);
  const fs::path one = Write("one.yaml", "name: many\nscenarios:\n" + items.substr(0, items.find('\n') + 1) + planners);
  const fs::path out_many = RunSuite(many, "many", "--jobs 2"), out_one = RunSuite(one, "one", "--jobs 1");
  const std::vector<fs::path> logs = OmplLogs(out_many), alone = OmplLogs(out_one);
  ASSERT_EQ(logs.size(), static_cast<size_t>(n));
  ASSERT_EQ(alone.size(), 1u);
  const auto size_alone = fs::file_size(alone[0]);
  const auto suite_size = fs::file_size(out_many / "suite.yaml");
  ASSERT_GT(suite_size, 4096u) << "the suite text must weigh against one log for this test to tell";
  std::uintmax_t total = 0;
  for (const auto& log : logs) {
    OmplLog parsed;
    ASSERT_TRUE(ParseOmplLog(Slurp(log), &parsed)) << log;
    EXPECT_LE(fs::file_size(log), size_alone + 256) << log;  // timing digits and the suite's size may differ
    EXPECT_EQ(Slurp(log).find(items.substr(0, items.find('\n'))), std::string::npos) << "the suite text in " << log;
    total += fs::file_size(log);
  }
  EXPECT_LE(total, static_cast<std::uintmax_t>(n) * (size_alone + 256));
}

// `vsplan bench --slurm`, against a stand-in sbatch that records its arguments (the live cluster is
// scripts/slurm_test.sh): the scripts, the job ids, the dependency, and a resubmission of the incomplete shards.
TEST_F(Bench, SlurmWritesTheArrayAndTheMergeAndResubmitsOnlyIncompleteShards) {
  const fs::path calls = dir_ / "sbatch_calls";
  const fs::path fake = Write("sbatch", "#!/bin/sh\necho \"$*\" >> " + calls.string() +
                                            "\nn=$(wc -l < " + calls.string() + ")\necho $((100 + n))\n");
  fs::permissions(fake, fs::perms::owner_all);
  const fs::path suite = MixedSuite(2, 1);  // 16 cases
  const fs::path out = dir_ / "merged";
  auto slurm = [&](const std::string& extra) {
    return Vsplan("bench " + suite.string() + " --out " + out.string() + " --slurm 4 " + extra);
  };
  const std::string env = "VSPLAN_SBATCH=" + fake.string() + " ";
  const Result dry = slurm("--dry-run --slurm-partition short --slurm-option account=proj");
  ASSERT_EQ(dry.code, 0) << dry.err;
  EXPECT_FALSE(fs::exists(calls)) << "--dry-run submitted something";
  const std::string array = Slurp(dir_ / "merged.slurm" / "array.sbatch");
  for (const char* line : {"#SBATCH --array=1-4", "#SBATCH --partition=short", "#SBATCH --account=proj",
                           "#SBATCH --cpus-per-task=2", "--shard $i/4", "--resume"}) {
    EXPECT_NE(array.find(line), std::string::npos) << line << " in\n" << array;
  }
  EXPECT_NE(Slurp(dir_ / "merged.slurm" / "merge.sbatch").find("bench merge --out '" + out.string() + "'"),
            std::string::npos);

  const std::string cmd = env + VSPLAN_BINARY + " bench " + suite.string() + " --out " + out.string() +
                          " --slurm 4 > " + (dir_ / "stdout").string() + " 2> " + (dir_ / "stderr").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << Slurp(dir_ / "stderr");
  std::vector<std::string> sent = Lines(Slurp(calls));
  ASSERT_EQ(sent.size(), 2u);
  EXPECT_NE(sent[0].find("--array=1-4"), std::string::npos) << sent[0];
  EXPECT_NE(sent[1].find("--dependency=afterok:101"), std::string::npos) << sent[1];
  EXPECT_NE(Slurp(dir_ / "stdout").find("merge job 102 (afterok:101)"), std::string::npos) << Slurp(dir_ / "stdout");

  // Shards 1 and 3 complete (run here as the array tasks would), 2 and 4 not: only 2 and 4 are resubmitted.
  for (int i : {1, 3}) {
    RunSuite(suite, "merged.slurm/shards/s" + std::to_string(i), "--jobs 1 --shard " + std::to_string(i) + "/4");
  }
  ASSERT_EQ(std::system(cmd.c_str()), 0) << Slurp(dir_ / "stderr");
  sent = Lines(Slurp(calls));
  ASSERT_EQ(sent.size(), 4u);
  EXPECT_NE(sent[2].find("--array=2,4 "), std::string::npos) << sent[2];
  // Another number of tasks on the same folder: refused (the shards would not match).
  const Result other = Vsplan("bench " + suite.string() + " --out " + out.string() + " --slurm 3 --dry-run");
  EXPECT_EQ(other.code, 2) << other.err;
  EXPECT_NE(other.err.find("4 tasks"), std::string::npos) << other.err;
  // --slurm with --shard, or a Slurm flag without --slurm: one line, exit 2.
  EXPECT_EQ(slurm("--shard 1/2").code, 2);
  EXPECT_EQ(Vsplan("bench " + suite.string() + " --out " + (dir_ / "x").string() + " --slurm-mem 1G").code, 2);
  EXPECT_EQ(slurm("--slurm-option 'bad key=1' --dry-run").code, 2);
  // sbatch failing: exit 4 with its message.
  const fs::path failing = Write("sbatch_fails", "#!/bin/sh\necho 'sbatch: error: invalid partition' >&2\nexit 1\n");
  fs::permissions(failing, fs::perms::owner_all);
  const std::string fcmd = "VSPLAN_SBATCH=" + failing.string() + " " + VSPLAN_BINARY + " bench " + suite.string() +
                           " --out " + (dir_ / "m2").string() + " --slurm 2 > /dev/null 2> " + (dir_ / "stderr").string();
  const int status = std::system(fcmd.c_str());
  EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 4);
  EXPECT_NE(Slurp(dir_ / "stderr").find("invalid partition"), std::string::npos) << Slurp(dir_ / "stderr");
}

TEST_F(Bench, GeneratedCaseRerunsAlone) {
  const fs::path suite = MixedSuite();
  const fs::path out = RunSuite(suite, "mixed", "--jobs 2");
  const Table t = ReadCsv(out / "runs.csv");
  const std::vector<std::string>& h = t[0];
  const auto col = [&](const std::string& n) { return std::find(h.begin(), h.end(), n) - h.begin(); };
  int checked = 0;
  for (size_t r = 1; r < t.size(); ++r) {
    const auto& row = t[r];
    // Instance 2 of the family, potential_field, both variants, repetition 1.
    if (row[0].find("-random_displacement_s7_i2-potential_field-") == std::string::npos ||
        row[0].find("-r1") == std::string::npos) {
      continue;
    }
    const fs::path yaml = dir_ / ("case" + std::to_string(r) + ".yaml");
    Result g = Vsplan("generate random_displacement --seed 7 --index 2 --param translation_m=0.25 --out " +
                      yaml.string());
    ASSERT_EQ(g.code, 0) << g.err;
    const std::string text = Slurp(yaml);
    g = Vsplan("generate random_displacement --seed 7 --index 2 --param translation_m=0.25 --out " + yaml.string());
    EXPECT_EQ(Slurp(yaml), text) << "generate is not deterministic";
    std::string sets = " --set noise.seed=" + row[col("noise_seed")];
    if (row[col("variant")] == "err10") sets += " --set estimated_camera.error_percent=10 --set noise.sigma_px=0.3";
    const fs::path run = dir_ / ("run" + std::to_string(r));
    const Result rr = Vsplan("run " + yaml.string() + " --planner potential_field" + sets + " --out " + run.string());
    if (row[col("status")] == "invalid_input") {  // refused by the planner: vsplan run says so, writes nothing
      EXPECT_EQ(rr.code, 2) << rr.err;
      EXPECT_NE(rr.err.find("(invalid_input)"), std::string::npos) << rr.err;
      EXPECT_FALSE(fs::exists(run));
      ++checked;
      continue;
    }
    ASSERT_EQ(rr.code, 0) << rr.err;
    const std::string json_text = Slurp(run / "summary.json");
    const nlohmann::json summary = nlohmann::json::parse(json_text, nullptr, false);
    ASSERT_TRUE(summary.is_object()) << json_text;
    EXPECT_EQ(summary["scenario"], row[col("scenario")]) << json_text;
    for (size_t c = kRunsFixedColumns; c + 1 < h.size(); ++c) {
      if (IsTimingColumn(h[c])) continue;
      const nlohmann::json& got = summary[h[c]];
      if (row[c].empty()) {
        EXPECT_TRUE(got.is_null()) << row[0] << ": " << h[c] << " in\n" << json_text;
      } else if (std::string(FindMetricSpec(h[c])->kind) == "status") {
        EXPECT_EQ(got, row[c]) << row[0] << ": " << h[c];
      } else {
        ASSERT_TRUE(got.is_number()) << row[0] << ": " << h[c] << " in\n" << json_text;
        EXPECT_EQ(got.get<double>(), std::stod(row[c])) << row[0] << ": " << h[c];
      }
    }
    ++checked;
  }
  EXPECT_EQ(checked, 2);
}

// In a suite, a problem the planner refuses is a row with status invalid_input (vsplan run exits 2 on it).
TEST_F(Bench, PlannerRefusalIsARowWithInvalidInput) {
  const fs::path suite = Write("refused.yaml", "name: refused\nscenarios:\n  - file: " +
                                                   SourcePath("bench/scenarios/paper/fig10.yaml") +
                                                   "\nplanners:\n  - name: potential_field\n"
                                                   "variants:\n  - name: given\n    set: {planner.poses: given}\n");
  const fs::path out = RunSuite(suite, "refused", "--jobs 1");
  const std::string runs = Slurp(out / "runs.csv");
  EXPECT_NE(runs.find(",invalid_input,invalid_input,"), std::string::npos) << runs;
}

TEST_F(Bench, OpticalAxisRotationSweep) {
  const fs::path suite = Write("sweep.yaml",
                               "name: sweep\nscenarios:\n  - {family: optical_axis_rotation, count: 5, to_deg: 180}\n"
                               "planners:\n  - name: ibvs_classic\n");
  const fs::path out = RunSuite(suite, "sweep", "--jobs 2");
  EXPECT_EQ(CaseIds(out / "runs.csv").size(), 5u);
  const fs::path yaml = dir_ / "i4.yaml";
  ASSERT_EQ(Vsplan("generate optical_axis_rotation --index 4 --param count=5 --out " + yaml.string()).code, 0);
  EXPECT_NE(Slurp(yaml).find("theta_u_deg: [0, 0, 180]"), std::string::npos) << Slurp(yaml);
  EXPECT_EQ(Vsplan("generate optical_axis_rotation --index 5 --param count=5 --out " + yaml.string()).code, 2);
}

TEST_F(Bench, OmplLogLoads) {
  const fs::path out = RunSuite(MixedSuite(), "mixed", "--jobs 2");
  // One experiment per scenario group; one planner per configuration (the variant is a run property).
  const std::vector<fs::path> logs = OmplLogs(out);
  ASSERT_EQ(logs.size(), 3u);
  std::vector<OmplLog> parsed(logs.size());
  size_t runs = 0;
  long successes = 0;
  std::string files;
  for (size_t i = 0; i < logs.size(); ++i) {
    ASSERT_TRUE(ParseOmplLog(Slurp(logs[i]), &parsed[i])) << logs[i];
    ASSERT_EQ(parsed[i].planners.size(), 2u) << logs[i];
    EXPECT_EQ(parsed[i].planners[0], "potential_field");
    for (const auto& r : parsed[i].runs) {
      runs += r.size();
      for (const auto& v : r) successes += v[3] == "1";  // property 4: success BOOLEAN
    }
    files += " " + logs[i].string();
  }
  EXPECT_EQ(parsed[0].experiment, "mixed/joint_limits");
  EXPECT_EQ(runs, 64u);

  std::string script = FindOnPath("ompl_benchmark_statistics");
  if (script.empty()) script = FindOnPath("ompl_benchmark_statistics.py");
  if (script.empty()) {
    GTEST_SKIP() << "ompl_benchmark_statistics(.py) is not installed (Debian package ompl-demos): the log was "
                    "checked by the parser in this test only";
  }
  const fs::path db = dir_ / "ompl.db";
  const Result r = [&] {
    const std::string cmd = script + files + " -d " + db.string() + " > " +
                            (dir_ / "stdout").string() + " 2>&1";
    const int status = std::system(cmd.c_str());
    return Result{WIFEXITED(status) ? WEXITSTATUS(status) : -1, Slurp(dir_ / "stdout"), ""};
  }();
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string count = (dir_ / "count.txt").string();
  const std::string py = "python3 -c \"import sqlite3; c = sqlite3.connect('" + db.string() +
                         "'); print(c.execute('select count(*) from runs').fetchone()[0], c.execute('select count(*) "
                         "from plannerConfigs').fetchone()[0], c.execute('select count(*) from runs where success = "
                         "1').fetchone()[0], c.execute('select count(*) from experiments').fetchone()[0])\" > " + count;
  ASSERT_EQ(std::system(py.c_str()), 0);
  EXPECT_EQ(Slurp(count), "64 2 " + std::to_string(successes) + " 3\n");
}

TEST_F(Bench, BadSuiteInput) {
  const std::string kp = SourcePath("bench/scenarios/paper/known_planar.yaml");
  const std::string head = "name: bad\nscenarios:\n  - file: " + kp + "\n";
  const std::pair<std::string, std::string> cases[] = {
      {"name: bad\nscenarioz: []\n", "scenarioz"},
      {"name: bad\nplanners: [{name: pbvs}]\n", "scenarios"},
      {head + "planners: [{name: potential_feld}]\n", "planners[1].name"},
      {head + "planners: [{name: potential_field, options: {gama: 1}}]\n", "planners[1].options.gama"},
      {head + "planners: [{name: potential_field, grid: {gamma: 1}}]\n", "planners[1].grid.gamma"},
      {head + "planners: [{name: pbvs}]\nrepetitions: -1\n", "repetitions"},
      {head + "planners: [{name: pbvs}]\nvariants: [{name: v, set: {control.gain: -1}}]\n", "control.gain"},
      {head + "planners: [{name: pbvs}]\nvariants: [{nam: v}]\n", "variants[1].nam"},
      {"name: bad\nscenarios:\n  - file: missing.yaml\nplanners: [{name: pbvs}]\n", "scenarios[1].file"},
      {"name: bad\nscenarios:\n  - {family: random_displacement, count: 2, tilt: 3}\nplanners: [{name: pbvs}]\n",
       "scenarios[1].tilt"},
      {"name: bad\nscenarios:\n  - {family: random_walk, count: 2}\nplanners: [{name: pbvs}]\n",
       "scenarios[1].family"},
      {"name: bad\nscenarios:\n  - {family: random_displacement}\nplanners: [{name: pbvs}]\n", "scenarios[1].count"},
      {"name: bad\nscenarios: [\n", "invalid YAML"},
  };
  int k = 0;
  for (const auto& c : cases) {
    const fs::path suite = Write("bad" + std::to_string(++k) + ".yaml", c.first);
    const fs::path out = dir_ / ("out" + std::to_string(k));
    const Result r = Vsplan("bench " + suite.string() + " --out " + out.string());
    EXPECT_EQ(r.code, 2) << c.first << r.err;
    EXPECT_EQ(r.err.rfind("vsplan: " + suite.string() + ": ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.second), std::string::npos) << c.second << " not in: " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(out)) << out;
  }
  const Result shard = Vsplan("bench " + SourcePath("bench/suites/smoke.yaml") + " --out " + (dir_ / "o").string() +
                              " --shard 0/2");
  EXPECT_EQ(shard.code, 2);
  EXPECT_NE(shard.err.find("--shard"), std::string::npos) << shard.err;
}

// Issue 25, finding 4: a suite file is at most 16 MiB and each scenario file it reads at most 1 MiB, checked on
// their sizes before reading (a 90 MB suite ran into bad_alloc); depth and scalars before parsing.
TEST_F(Bench, SuiteInputIsBoundedBeforeParsing) {
  const std::string kp = SourcePath("bench/scenarios/paper/known_planar.yaml");
  const std::string tail = "scenarios:\n  - file: " + kp + "\nplanners: [{name: pbvs}]\n";
  const auto padded = [&](const std::string& name, const std::string& text, long long bytes) {
    const fs::path p = Write(name, text);
    std::ofstream(p, std::ios::app) << std::string(static_cast<size_t>(bytes - static_cast<long long>(text.size())), '\n');
    return p;
  };
  const fs::path big = padded("big.yaml", "name: big\n" + tail, kMaxSuiteFileMiB * 1048576 + 1);
  const Result r = Vsplan("bench " + big.string() + " --out " + (dir_ / "o1").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(r.err, "vsplan: " + big.string() + ": the file is 16777217 bytes, more than the 16 MiB (16777216 bytes) "
                   "allowed for a suite file (VSPLAN_MAX_INPUT_MB=N raises it to N MiB)\n");
  EXPECT_FALSE(fs::exists(dir_ / "o1"));
  // A scenario file of the suite: its own cap, under its item's key.
  const std::string kp_text = Slurp(kp);
  const fs::path big_scenario = padded("big_scenario.yaml", kp_text, kMaxScenarioFileMiB * 1048576 + 1);
  Suite suite;
  std::string error;
  EXPECT_FALSE(LoadSuiteFromString("name: s\nscenarios:\n  - file: " + big_scenario.string() +
                                       "\nplanners: [{name: pbvs}]\n",
                                   (dir_ / "s.yaml").string(), BuiltinRegistry(), &suite, &error));
  EXPECT_EQ(error, (dir_ / "s.yaml").string() + ": scenarios[1].file: '" + big_scenario.string() +
                       "': the file is 1048577 bytes, more than the 1 MiB (1048576 bytes) allowed for a scenario file "
                       "(VSPLAN_MAX_INPUT_MB=N raises it to N MiB)");
  // The variable replaces the caps.
  ::setenv("VSPLAN_MAX_INPUT_MB", "2", 1);
  EXPECT_TRUE(LoadSuiteFromString("name: s\nscenarios:\n  - file: " + big_scenario.string() +
                                      "\nplanners: [{name: pbvs}]\n",
                                  (dir_ / "s.yaml").string(), BuiltinRegistry(), &suite, &error))
      << error;
  ::unsetenv("VSPLAN_MAX_INPUT_MB");
  // Depth and scalar sizes.
  EXPECT_FALSE(LoadSuiteFromString("name: s\n" + tail + "variants: " + std::string(100000, '['), "s.yaml",
                                   BuiltinRegistry(), &suite, &error));
  EXPECT_EQ(error.rfind("s.yaml: line ", 0), 0u) << error;
  EXPECT_NE(error.find(": variants[1][1]"), std::string::npos) << error;
  EXPECT_NE(error.find("nesting deeper than 64 levels of lists and maps"), std::string::npos) << error;
  EXPECT_FALSE(LoadSuiteFromString("name: s\ndescription: " + std::string(100000, 'd') + "\n" + tail, "s.yaml",
                                   BuiltinRegistry(), &suite, &error));
  EXPECT_EQ(error, "s.yaml: description: a value of 100000 bytes ('dddddddddddddddddddd...'), more than the 65536 "
                   "bytes (64 KiB) allowed for one scalar");
}

// Issue 25, finding 9: a unit slip in a suite's scenario (its file or a variant) is a warning, once per file item
// and variant, in suite order; the suite runs as before.
TEST(SuiteValidation, AUnitSlipIsWarnedOncePerFileItemAndVariant) {
  const std::string kp = SourcePath("bench/scenarios/paper/known_planar.yaml");
  Suite suite;
  std::string error;
  ASSERT_TRUE(LoadSuiteFromString("name: s\nrepetitions: 3\nscenarios:\n  - file: " + kp +
                                      "\n  - {family: random_displacement, count: 3}\n"
                                      "planners: [{name: pbvs}, {name: ibvs_classic}]\n"
                                      "variants:\n  - name: nominal\n  - name: ms\n    set: {control.period_s: 40}\n",
                                  "s.yaml", BuiltinRegistry(), &suite, &error))
      << error;
  std::ostringstream log;
  {
    const LogSinkScope scope(&log, LogLevel::kWarn);
    ASSERT_TRUE(ValidateSuiteCases(&suite, BuiltinRegistry(), &error, 2)) << error;
  }
  const std::string where = "vsplan: warning: s.yaml: scenarios[1] (" + kp + ") with variant 'ms': ";
  EXPECT_EQ(log.str(), where +
                           "control.period_s: 40 s is outside the plausible range [0.0001, 1] s of a control period "
                           "(milliseconds written as seconds?)\n" +
                           where +
                           "control.gain x control.period_s = 5 x 40 s = 200, above 1: the discrete loop e(k+1) = "
                           "(1 - gain T) e(k) overshoots every period above 1 and diverges above 2\n");
}

// The limits and the degenerate-target thresholds refuse no shipped input: every scenario file loads, every
// suite loads and validates (a family for its first kEagerFamilyInstances instances, all of random.yaml's).
TEST(SuiteValidation, EveryShippedScenarioAndSuiteLoads) {
  int scenarios = 0, suites = 0;
  for (const auto& e : fs::recursive_directory_iterator(SourcePath("bench/scenarios"))) {
    if (e.path().extension() != ".yaml") continue;
    Scenario sc;
    std::string error;
    EXPECT_TRUE(LoadScenario(e.path().string(), {}, &sc, &error)) << error;
    ++scenarios;
  }
  for (const auto& e : fs::directory_iterator(SourcePath("bench/suites"))) {
    if (e.path().extension() != ".yaml") continue;
    Suite suite;
    std::string error;
    EXPECT_TRUE(LoadSuite(e.path().string(), BuiltinRegistry(), &suite, &error) &&
                ValidateSuiteCases(&suite, BuiltinRegistry(), &error))
        << error;
    ++suites;
  }
  EXPECT_GT(scenarios, 5);
  EXPECT_GE(suites, 4);
}

// A suite of 1e8 generated cases (the documented maximum) is not loaded case by case before the first run:
// its first kEagerFamilyInstances instances are, the others as each case runs.
TEST(SuiteValidation, HugeFamilyIsValidatedLazily) {
  const std::string text =
      "name: huge\nscenarios:\n  - {family: random_displacement, count: 100000000}\nplanners:\n  - name: pbvs\n"
      "variants:\n  - {name: a}\n  - {name: b, set: {planner.max_time_s: 7}}\n";
  Suite suite;
  std::string error;
  ASSERT_TRUE(LoadSuiteFromString(text, "huge.yaml", BuiltinRegistry(), &suite, &error)) << error;
  EXPECT_EQ(CaseCount(suite), 200000000L);
  ASSERT_TRUE(ValidateSuiteCases(&suite, BuiltinRegistry(), &error)) << error;
  EXPECT_DOUBLE_EQ(suite.plan_time_limit_s, 30.0);  // exact: a generated text never sets planner.max_time_s
  // A case far beyond the eager ones is built (and checked) when it runs.
  Scenario sc;
  ASSERT_TRUE(BuildCaseScenario(suite, CaseAt(suite, 199999999L), BuiltinRegistry(), &sc, &error)) << error;
  EXPECT_EQ(sc.name, "random_displacement_s1_i99999999");
}

// The run order of an unsharded suite (ExecutionIndex): a bijection of the case indices that keeps each
// problem instance's cases together, runs its planner configurations in an order shuffled per instance (the
// same order every time), and keeps the variants and repetitions of one configuration in order. Over many
// instances every configuration runs first, and after each of the others, some of the time.
TEST(SuiteValidation, ExecutionOrderShufflesThePlannerConfigurationsOfEachInstance) {
  const std::string text =
      "name: order\nrepetitions: 2\nscenarios:\n  - {family: random_displacement, count: 299}\n"
      "  - file: " + SourcePath("bench/scenarios/paper/known_planar.yaml") + "\n"
      "planners:\n  - name: pbvs\n  - name: ibvs_classic\n  - name: straight_line\n"
      "variants:\n  - {name: a}\n  - {name: b, set: {planner.max_time_s: 7}}\n";
  Suite suite;
  std::string error;
  ASSERT_TRUE(LoadSuiteFromString(text, "order.yaml", BuiltinRegistry(), &suite, &error)) << error;
  const long total = CaseCount(suite), per = 3 * 2 * 2;
  ASSERT_EQ(total, 300 * per);
  std::set<long> seen;
  std::map<int, int> first;                  // configuration -> instances it runs first on
  std::map<std::pair<int, int>, int> after;  // (configuration, the one run just before it) -> count
  for (long k = 0; k < total; ++k) {
    const long index = ExecutionIndex(suite, k);
    ASSERT_EQ(index, ExecutionIndex(suite, k));
    ASSERT_GE(index, 0);
    ASSERT_LT(index, total);
    EXPECT_TRUE(seen.insert(index).second) << "index " << index << " twice";
    EXPECT_EQ(index / per, k / per) << "case " << k << " left its instance";
    EXPECT_EQ(index % 4, k % 4) << "case " << k << ": variants and repetitions keep their order";
    const int planner = CaseAt(suite, index).planner;
    if (k % per == 0) ++first[planner];
    if (k % 4 == 0 && k % per != 0) ++after[{planner, CaseAt(suite, ExecutionIndex(suite, k - 1)).planner}];
  }
  EXPECT_EQ(seen.size(), static_cast<size_t>(total));
  for (int p = 0; p < 3; ++p) {
    EXPECT_GE(first[p], 60) << "configuration " << p;  // 100 expected of 300
    for (int q = 0; q < 3; ++q) {
      if (q != p) {
        EXPECT_GE((after[{p, q}]), 40) << p << " after " << q;  // 100 expected
      }
    }
  }
  // One planner configuration: the suite order itself.
  Suite one;
  ASSERT_TRUE(LoadSuiteFromString("name: one\nscenarios:\n  - {family: random_displacement, count: 5}\n"
                                  "planners:\n  - name: pbvs\n", "one.yaml", BuiltinRegistry(), &one, &error))
      << error;
  for (long k = 0; k < CaseCount(one); ++k) EXPECT_EQ(ExecutionIndex(one, k), k);
}

// count x planners x variants x repetitions overflowed CaseCount's long product; the total has a maximum.
TEST(SuiteValidation, CaseCountHasADocumentedMaximum) {
  Suite suite;
  std::string error;
  const std::string text = "name: big\nscenarios:\n  - {family: random_displacement, count: 100000000}\n"
                           "planners:\n  - name: pbvs\n  - name: ibvs_classic\nrepetitions: 1000000\n";
  EXPECT_FALSE(LoadSuiteFromString(text, "big.yaml", BuiltinRegistry(), &suite, &error));
  EXPECT_NE(error.find("big.yaml: (top level): the suite expands to 2e+14 cases"), std::string::npos) << error;
  EXPECT_NE(error.find("more than the 1000000000 allowed"), std::string::npos) << error;
}

// The grid's product of list sizes was checked once at the end, after it could have wrapped around.
TEST(SuiteValidation, GridCombinationsAreBoundedAsTheyGrow) {
  std::string list = "[";
  for (int i = 0; i < 65536; ++i) list += (i ? "," : "") + std::to_string(i + 2);
  list += "]";
  // 65536^4 = 2^64 wraps a 64-bit size_t to 0: the item silently expanded into no planner configuration.
  const std::string text = "name: g\nscenarios: [{family: random_displacement, count: 1}]\nplanners:\n"
                           "  - name: potential_field\n    grid: {n_poses: " + list + ", stall_window: " + list +
                           ", max_escapes: " + list + ", max_steps_factor: " + list + "}\n";
  Suite suite;
  std::string error;
  EXPECT_FALSE(LoadSuiteFromString(text, "g.yaml", BuiltinRegistry(), &suite, &error));
  EXPECT_NE(error.find("planners[1].grid: more than 100000 combinations"), std::string::npos) << error;
}

// A planner option a variant sets that no planner of the suite has is a typo; one that some planner has is
// carried across and, where dropped, reported in unused_keys.
TEST(SuiteValidation, VariantPlannerOptionsAreUsedOrReported) {
  const std::string kp = SourcePath("bench/scenarios/paper/known_planar.yaml");
  const std::string head = "name: v\nscenarios:\n  - file: " + kp + "\nplanners:\n  - name: potential_field\n"
                           "  - name: pbvs\n";
  Suite suite;
  std::string error;
  ASSERT_TRUE(LoadSuiteFromString(head + "variants: [{name: t, set: {planner.options.gama: 2}}]\n", "v.yaml",
                                  BuiltinRegistry(), &suite, &error))
      << error;
  EXPECT_FALSE(ValidateSuiteCases(&suite, BuiltinRegistry(), &error));
  EXPECT_NE(error.find("variants[1].set: planner.options.gama: no planner of the suite has this option"),
            std::string::npos)
      << error;

  ASSERT_TRUE(LoadSuiteFromString(head + "variants: [{name: t, set: {planner.options.gamma: 2}}]\n", "v.yaml",
                                  BuiltinRegistry(), &suite, &error))
      << error;
  ASSERT_TRUE(ValidateSuiteCases(&suite, BuiltinRegistry(), &error)) << error;
  Scenario pf, pbvs;
  ASSERT_TRUE(BuildCaseScenario(suite, CaseAt(suite, 0), BuiltinRegistry(), &pf, &error)) << error;
  ASSERT_TRUE(BuildCaseScenario(suite, CaseAt(suite, 1), BuiltinRegistry(), &pbvs, &error)) << error;
  EXPECT_EQ(pf.planner, "potential_field");
  EXPECT_TRUE(pf.unused_keys.empty());
  EXPECT_EQ(pbvs.planner, "pbvs");
  // known_planar's own options (gamma, chi, alpha_px, n_poses) are for potential_field, not pbvs.
  EXPECT_EQ(pbvs.unused_keys, std::vector<std::string>({"planner.options.alpha_px", "planner.options.chi",
                                                        "planner.options.gamma", "planner.options.n_poses"}));
  RunOutput out;
  ASSERT_TRUE(RunScenario(pbvs, BuiltinRegistry(), "", &out, &error)) << error;
  EXPECT_EQ(out.summary.unused_keys, pbvs.unused_keys);
}

TEST(SuiteValidation, MessagesAreOneLine) {
  Suite suite;
  std::string error;
  EXPECT_FALSE(LoadSuiteFromString("name: x\nscenarios: [{file: \"a\\nb.yaml\"}]\nplanners: [{name: pbvs}]\n",
                                   "s.yaml", BuiltinRegistry(), &suite, &error));
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  EXPECT_NE(error.find("a\\nb.yaml"), std::string::npos) << error;
  EXPECT_FALSE(LoadSuiteFromString("name: x\n\"bad\\x01key\": 1\n", "s.yaml", BuiltinRegistry(), &suite, &error));
  EXPECT_NE(error.find("bad\\x01key: unknown key"), std::string::npos) << error;
  EXPECT_FALSE(LoadSuiteFromString("name: x\nscenarios: [\n  {\n", "s.yaml", BuiltinRegistry(), &suite, &error));
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
}

// --shard was read with sscanf("%d/%d"): an overflowing number was undefined behaviour.
TEST_F(Bench, ShardIsRangeChecked) {
  for (const char* shard : {"1/99999999999999999999", "1/0x2", "-1/2", "1/2x", "2/1", "1/ 2"}) {
    const Result r = Vsplan("bench " + SourcePath("bench/suites/smoke.yaml") + " --out " + (dir_ / "o").string() +
                            " --shard '" + shard + "'");
    EXPECT_EQ(r.code, 2) << shard;
    EXPECT_NE(r.err.find(std::string("--shard '") + shard + "': expected I/N"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "o"));
  }
}

// --index and --seed were read by CLI11 into integers: 99999999999999999999 wrapped, -1 became 2^64 - 1.
TEST_F(Bench, GenerateIndexAndSeedAreRangeChecked) {
  const std::string out = (dir_ / "c.yaml").string();
  const std::pair<std::string, std::string> cases[] = {
      {"--index 99999999999999999999", "--index: must be an integer in [0, 9223372036854775806], got '99999999999999999999'"},
      {"--index=-1", "--index: must be an integer in [0, "},
      {"--index 0x10", "--index: expected an integer, got '0x10'"},
      {"--index 5 --seed=-1", "--seed: must be an integer in [0, 18446744073709551615], got '-1'"},
      {"--index 5 --seed 18446744073709551616", "--seed: must be an integer in [0, 18446744073709551615]"},
      {"--index 5 --seed 1e3", "--seed: expected an unsigned integer (digits only), got '1e3'"},
      {"--index 5 --param count=1e300", "count: must be an integer in [1, 100000000], got '1e300'"},
      {"--index 5 --param translation_m=0x1", "translation_m: expected a number, got '0x1' (only decimal"},
  };
  for (const auto& c : cases) {
    const Result r = Vsplan("generate random_displacement " + c.first + " --out " + out);
    EXPECT_EQ(r.code, 2) << c.first << ": " << r.err;
    EXPECT_NE(r.err.find(c.second), std::string::npos) << c.first << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
  const Result ok = Vsplan("generate random_displacement --index 3 --seed 18446744073709551615 --out " + out);
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_NE(Slurp(out).find("name: random_displacement_s18446744073709551615_i3"), std::string::npos);
}


// ---------------------------------------------------------------------------------------------------------
// The hard families (docs/bench.md, "The hard families"): each generator is deterministic (the same case for
// the same seed and index, whatever the count), every case loads, and each family's defining property holds
// on its first cases.

FamilyConfig HardFamily(const std::string& family, long count,
                        const std::vector<std::pair<std::string, std::string>>& params = {}) {
  FamilyConfig c;
  std::string error;
  EXPECT_TRUE(MakeFamilyConfig(family, 7, count, params, &c, &error)) << error;
  return c;
}

std::string HardCase(const FamilyConfig& c, long index) {
  std::string yaml, error;
  EXPECT_TRUE(GenerateCaseYaml(c, index, &yaml, &error)) << error;
  return yaml;
}

// Generates the first n cases of `family` (seed 7), checks that case 2 is the same text whatever the count,
// and returns the loaded scenarios.
std::vector<Scenario> HardCases(const std::string& family, int n) {
  EXPECT_EQ(HardCase(HardFamily(family, 3), 2), HardCase(HardFamily(family, 100000), 2)) << family;
  EXPECT_EQ(HardCase(HardFamily(family, 50), 2), HardCase(HardFamily(family, 50), 2)) << family;
  EXPECT_NE(HardCase(HardFamily(family, 50), 2), HardCase(HardFamily(family, 50), 3)) << family;
  const FamilyConfig c = HardFamily(family, n);
  std::vector<Scenario> out;
  for (int i = 0; i < n; ++i) {
    Scenario sc;
    std::string error;
    EXPECT_TRUE(LoadScenarioFromString(HardCase(c, i), GeneratedCaseName(c, i), {}, &sc, &error)) << error;
    out.push_back(sc);
  }
  return out;
}

// The min margin of the target's image in the initial (initial = true) or desired camera, true camera.
double HardMargin(const Scenario& sc, bool initial) {
  const Pose cTo = initial ? sc.desired_T_initial.Inverse() * sc.desired_T_target : sc.desired_T_target;
  ImageVec s;
  PointVec Z;
  EXPECT_TRUE(ProjectPoints(sc.camera_true, cTo, sc.points_target, &s, &Z, 0.05));
  return sc.camera_true.MinMarginPx(s);
}

double RotationDeg(const Pose& p) { return RotationToThetaU(p.R).norm() * 180.0 / 3.14159265358979323846; }

TEST(HardFamilies, GivenDisplacementKeepsThePapersDisplacementAndBothImages) {
  const std::vector<Scenario> cases = HardCases("given_displacement", 12);
  // The paper's quoted displacement in the convention of known_planar.yaml: the initial camera at -t in F*.
  Scenario paper;
  std::string error;
  ASSERT_TRUE(LoadScenario(SourcePath("bench/scenarios/paper/known_planar.yaml"), {}, &paper, &error)) << error;
  int planar = 0;
  for (const Scenario& sc : cases) {
    EXPECT_LT((sc.desired_T_initial.t - paper.desired_T_initial.t).norm(), 1e-12) << sc.name;
    EXPECT_LT((sc.desired_T_initial.R - paper.desired_T_initial.R).norm(), 1e-12) << sc.name;
    EXPECT_GE(sc.points_target.cols(), 4);
    EXPECT_LE(sc.points_target.cols(), 12);
    EXPECT_GE(HardMargin(sc, true), 20.0) << sc.name;
    EXPECT_GE(HardMargin(sc, false), 20.0) << sc.name;
    planar += sc.points_target.row(2).cwiseAbs().maxCoeff() == 0.0 ? 1 : 0;
  }
  EXPECT_GT(planar, 0);                                     // planar targets ...
  EXPECT_LT(planar, static_cast<int>(cases.size()));        // ... and non-planar ones
}

TEST(HardFamilies, LargeRotationTurnsByAtLeast90DegreesAboutANearOpticalAxis) {
  for (const Scenario& sc : HardCases("large_rotation", 12)) {
    const double angle = RotationDeg(sc.desired_T_initial);
    EXPECT_GE(angle, 150.0 - 1e-9) << sc.name;  // the default range [150, 180] of [90, 180]
    EXPECT_LE(angle, 180.0 + 1e-9) << sc.name;
    const Eigen::Vector3d axis = RotationToThetaU(sc.desired_T_initial.R).normalized();
    EXPECT_GE(std::abs(axis.z()), std::cos(30.0 * 3.14159265358979323846 / 180.0) - 1e-9) << sc.name;
    EXPECT_GE(HardMargin(sc, true), 20.0) << sc.name;
    EXPECT_GE(HardMargin(sc, false), 20.0) << sc.name;
  }
  // The parameters reach the draw: a range of [90, 100] deg is honoured.
  const FamilyConfig c = HardFamily("large_rotation", 5, {{"rotation_min_deg", "90"}, {"rotation_max_deg", "100"}});
  for (int i = 0; i < 5; ++i) {
    Scenario sc;
    std::string error;
    ASSERT_TRUE(LoadScenarioFromString(HardCase(c, i), "x", {}, &sc, &error)) << error;
    EXPECT_GE(RotationDeg(sc.desired_T_initial), 90.0 - 1e-9);
    EXPECT_LE(RotationDeg(sc.desired_T_initial), 100.0 + 1e-9);
  }
}

TEST(HardFamilies, BorderStartBeginsWithinTheBandOfTheBorder) {
  for (const Scenario& sc : HardCases("border_start", 12)) {
    EXPECT_GE(HardMargin(sc, true), 10.0) << sc.name;
    EXPECT_LE(HardMargin(sc, true), 40.0) << sc.name;
    EXPECT_GE(HardMargin(sc, false), 20.0) << sc.name;
  }
}

TEST(HardFamilies, ArmWorkspaceStraightPathLeavesAJointRange) {
  for (const Scenario& sc : HardCases("arm_workspace", 6)) {
    ASSERT_TRUE(sc.has_robot);
    EXPECT_TRUE(sc.robot.WithinLimits(sc.q_initial)) << sc.name;
    EXPECT_GE(HardMargin(sc, true), 20.0) << sc.name;
    EXPECT_GE(HardMargin(sc, false), 20.0) << sc.name;
    // straight_line's own plan (the potential field without repulsion) drives a joint out of its range,
    // without meeting a singularity of the arm on the way.
    RunOutput out;
    std::string error;
    ASSERT_TRUE(RunScenario(sc, BuiltinRegistry(), "straight_line", &out, &error)) << error;
    ASSERT_FALSE(out.plan.joints.empty()) << sc.name << ": " << out.plan.message;
    EXPECT_EQ(out.plan.message.find("singularity"), std::string::npos) << sc.name << ": " << out.plan.message;
    EXPECT_LT(out.summary.planned_min_joint_margin, 0.0) << sc.name;
  }
  EXPECT_EQ(HardCases("arm_workspace", 2)[0].robot.name(), "viper850");  // even indices: viper850
  EXPECT_EQ(HardCases("arm_workspace", 2)[1].robot.name(), "afma6");     // odd: afma6
}

TEST(HardFamilies, UnknownCalibratedHasAWrongCameraAndAWrongDistance) {
  int planar = 0;
  const std::vector<Scenario> cases = HardCases("unknown_calibrated", 12);
  for (const Scenario& sc : cases) {
    EXPECT_FALSE(sc.target_known) << sc.name;
    const double error = sc.camera_estimated.au / sc.camera_true.au - 1.0;
    EXPECT_GE(error, -1e-12) << sc.name;
    EXPECT_LE(error, 0.5 + 1e-12) << sc.name;
    Eigen::Vector3d n;
    double d_star = 0.0;
    ASSERT_TRUE(TruePlane(sc, &n, &d_star)) << sc.name;
    EXPECT_GE(sc.d_hat_m / d_star, 0.5 - 1e-9) << sc.name;
    EXPECT_LE(sc.d_hat_m / d_star, 2.0 + 1e-9) << sc.name;
    EXPECT_GT(std::abs(sc.d_hat_m / d_star - 1.0), 1e-6) << sc.name;
    planar += sc.target_kind == "planar4" ? 1 : 0;
  }
  EXPECT_GT(planar, 0);
  EXPECT_LT(planar, static_cast<int>(cases.size()));
}

TEST(HardFamilies, ShippedHardSuitesLoad) {
  int suites = 0;
  for (const auto& e : fs::directory_iterator(SourcePath("bench/suites/hard"))) {
    if (e.path().extension() != ".yaml") continue;
    Suite suite;
    std::string error;
    EXPECT_TRUE(LoadSuite(e.path().string(), BuiltinRegistry(), &suite, &error)) << error;
    EXPECT_GE(CaseCount(suite), 500L * 8) << e.path();
    ++suites;
  }
  EXPECT_EQ(suites, 6);  // the five of issue 12 and unknown_uncalibrated (issue 26)
}

// Escape switch_repulsion (planners/potential_field, docs/potential_field.md): case 0 of the shipped
// given_displacement suite (seed 1) ends in local_minimum with the paper's pseudo-inverse forces; with the
// escape it is a success whose route (the gradient form, planned again from the start) is in the message.
RunOutput HardRun(Scenario sc, const std::vector<std::pair<std::string, std::string>>& options) {
  for (const auto& kv : options) sc.planner_options.Set(kv.first, kv.second);
  RunOutput out;
  std::string error;
  EXPECT_TRUE(RunScenario(sc, BuiltinRegistry(), "potential_field", &out, &error)) << error;
  return out;
}

TEST(HardFamilies, SwitchRepulsionEscapeTurnsAStalledCaseIntoASuccess) {
  FamilyConfig c;
  std::string error;
  ASSERT_TRUE(MakeFamilyConfig("given_displacement", 1, 500, {}, &c, &error)) << error;
  Scenario sc;
  ASSERT_TRUE(LoadScenarioFromString(HardCase(c, 0), "case0", {}, &sc, &error)) << error;
  const RunOutput stalled = HardRun(sc, {{"repulsion", "pseudo_inverse"}, {"escape", "raise_gains"}});
  ASSERT_EQ(stalled.plan.status, Status::kLocalMinimum) << stalled.plan.message;
  const RunOutput escaped = HardRun(sc, {{"repulsion", "pseudo_inverse"}, {"escape", "switch_repulsion"}});
  EXPECT_EQ(escaped.plan.status, Status::kSuccess) << escaped.plan.message;
  EXPECT_EQ(escaped.summary.status, Status::kSuccess) << escaped.summary.message;
  EXPECT_NE(escaped.plan.message.find("route: repulsion gradient"), std::string::npos) << escaped.plan.message;
  EXPECT_GE(escaped.summary.planned_min_margin_px, 0.0);
  // The default (raise_gains, the paper's) is unchanged: the same stall.
  EXPECT_EQ(HardRun(sc, {{"repulsion", "pseudo_inverse"}, {"escape", "raise_gains"}}).plan.status,
            Status::kLocalMinimum);
  PotentialFieldOptions bad;
  Options jump;
  jump.Set("escape", "jump");
  EXPECT_FALSE(PotentialFieldOptions::FromOptions(jump, &bad, &error));
  EXPECT_NE(error.find("option 'escape'"), std::string::npos) << error;
}

// No escape returns a success whose planned margin or joint margin is negative.
TEST(HardFamilies, SwitchRepulsionEscapeNeverSucceedsOutsideTheImageOrTheJointRanges) {
  int successes = 0;
  for (const std::string family : {"given_displacement", "border_start", "arm_workspace"}) {
    const int n = family == "arm_workspace" ? 4 : 8;
    const FamilyConfig c = HardFamily(family, n);
    for (int i = 0; i < n; ++i) {
      Scenario sc;
      std::string error;
      ASSERT_TRUE(LoadScenarioFromString(HardCase(c, i), GeneratedCaseName(c, i), {}, &sc, &error)) << error;
      const RunOutput out =
          HardRun(sc, {{"attraction", "pose"}, {"repulsion", "pseudo_inverse"}, {"escape", "switch_repulsion"}});
      if (out.plan.status != Status::kSuccess) continue;
      ++successes;
      EXPECT_GE(out.summary.planned_min_margin_px, 0.0) << sc.name;
      if (sc.has_robot) {
        EXPECT_GE(out.summary.planned_min_joint_margin, 0.0) << sc.name;
      }
    }
  }
  EXPECT_GT(successes, 0);
}

// Escapes random_walk, virtual_goal and hybrid_rrtconnect (docs/potential_field.md, "Escapes"): generated
// cases of the arm_workspace suite (seed 1) that stall with the gradient form and the joint fade and that each
// escape solves; the route is in the message, and the same case gives the same plan twice.
Scenario ArmCase(long index, std::uint64_t seed = 1) {
  FamilyConfig c;
  std::string error;
  EXPECT_TRUE(MakeFamilyConfig("arm_workspace", seed, 500, {}, &c, &error)) << error;
  Scenario sc;
  EXPECT_TRUE(LoadScenarioFromString(HardCase(c, index), GeneratedCaseName(c, index), {}, &sc, &error)) << error;
  return sc;
}

void ExpectEscapeSolves(long index, const std::string& escape) {
  const Scenario sc = ArmCase(index);
  // The pose descent's stall (the joint descent, the default with an arm, solves these cases by itself).
  const std::vector<std::pair<std::string, std::string>> base = {
      {"attraction", "pose"}, {"repulsion", "gradient"}, {"joint_fade_radius", "2"}, {"escape", "raise_gains"}};
  const RunOutput stalled = HardRun(sc, base);
  ASSERT_NE(stalled.plan.status, Status::kSuccess) << sc.name << ": " << stalled.plan.message;
  auto with = base;
  with.back().second = escape;
  const RunOutput escaped = HardRun(sc, with);
  EXPECT_EQ(escaped.plan.status, Status::kSuccess) << sc.name << ": " << escaped.plan.message;
  EXPECT_EQ(escaped.summary.status, Status::kSuccess) << sc.name << ": " << escaped.summary.message;
  EXPECT_NE(escaped.plan.message.find("route: " + escape), std::string::npos) << escaped.plan.message;
  EXPECT_GE(escaped.summary.planned_min_margin_px, 0.0);
  EXPECT_GE(escaped.summary.planned_min_joint_margin, 0.0);
  const RunOutput again = HardRun(sc, with);
  ASSERT_EQ(again.plan.poses_Y.size(), escaped.plan.poses_Y.size());
  EXPECT_EQ(again.plan.poses_Y.back(), escaped.plan.poses_Y.back());
  EXPECT_EQ(again.plan.message, escaped.plan.message);
}

TEST(HardFamilies, RandomWalkEscapeTurnsAStalledCaseIntoASuccess) { ExpectEscapeSolves(394, "random_walk"); }
TEST(HardFamilies, VirtualGoalEscapeTurnsAStalledCaseIntoASuccess) { ExpectEscapeSolves(394, "virtual_goal"); }
TEST(HardFamilies, HybridRrtConnectEscapeTurnsAStalledCaseIntoASuccess) { ExpectEscapeSolves(0, "hybrid_rrtconnect"); }

// A Termination whose callback spins for `spin_us` at every poll: the planner runs as on a machine many times
// more loaded, with the same draws.
Termination SlowedTermination(int spin_us) {
  Termination t;
  t.cancel = [spin_us] {
    const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(spin_us);
    while (std::chrono::steady_clock::now() < until) {
    }
    return false;
  };
  return t;
}

// hybrid_rrtconnect's sampling budget is an iteration count (hybrid_iterations), not the clock: arm_workspace
// seed 2 case 10, whose ompl_rrtconnect search takes some 10^4 iterations, gives the same plan when every
// poll of the clock is slowed down (with the former 1 s of wall time the slowed search was cut short).
TEST(HardFamilies, HybridRrtConnectBudgetDoesNotDependOnTheMachinesSpeed) {
  const Scenario sc = ArmCase(10, 2);
  std::string error;
  const PlanningProblem problem = MakeProblem(sc, &error);
  ASSERT_TRUE(error.empty()) << error;
  Options pose;
  pose.Set("attraction", "pose");  // the pose descent stalls here and the hybrid plans (the joint descent does not)
  std::unique_ptr<Planner> pf = BuiltinRegistry().Create("potential_field", pose, &error);
  ASSERT_TRUE(pf) << error;
  const PlanResult fast = pf->Solve(problem, Termination());
  ASSERT_EQ(fast.status, Status::kSuccess) << fast.message;
  ASSERT_NE(fast.message.find("route: hybrid_rrtconnect"), std::string::npos) << fast.message;
  const PlanResult slow = pf->Solve(problem, SlowedTermination(20));
  EXPECT_EQ(slow.status, fast.status) << slow.message;
  EXPECT_EQ(slow.message, fast.message);
  ASSERT_EQ(slow.poses_Y.size(), fast.poses_Y.size());
  for (size_t k = 0; k < fast.poses_Y.size(); ++k) ASSERT_EQ(slow.poses_Y[k], fast.poses_Y[k]) << "pose " << k;
}

// hybrid_attempts (default 2, docs/potential_field.md): when the first sampling search gives no valid path, a
// second one is made with the next seed (seed + 7919), and the route names it. The registry's ompl_rrtconnect
// is replaced by one that refuses its first search (not_converged after a search) and hands the others to the
// real planner, on the case ExpectEscapeSolves(0, "hybrid_rrtconnect") solves; with hybrid_attempts 1 the
// refusal is the result.
TEST(HardFamilies, HybridRrtConnectMakesASecondSearchWithTheNextSeed) {
  const Scenario sc = ArmCase(0);
  std::string error;
  const PlanningProblem problem = MakeProblem(sc, &error);
  ASSERT_TRUE(error.empty()) << error;
  auto seeds = std::make_shared<std::vector<int>>();
  class RefusesFirst : public Planner {
   public:
    RefusesFirst(std::unique_ptr<Planner> real, int seed, std::shared_ptr<std::vector<int>> seeds)
        : real_(std::move(real)), seed_(seed), seeds_(std::move(seeds)) {}
    std::string name() const override { return "ompl_rrtconnect"; }
    PlanResult Solve(const PlanningProblem& p, const Termination& t) override {
      seeds_->push_back(seed_);
      if (seeds_->size() > 1) return real_->Solve(p, t);
      PlanResult r;
      r.status = Status::kNotConverged;
      r.message = "refused on purpose";
      r.iterations = 10;  // a search that ran
      return r;
    }

   private:
    std::unique_ptr<Planner> real_;
    int seed_;
    std::shared_ptr<std::vector<int>> seeds_;
  };
  const PlannerSpec* real_spec = BuiltinRegistry().Find("ompl_rrtconnect");
  ASSERT_NE(real_spec, nullptr);
  Registry reg;
  RegisterPotentialField(&reg);
  ASSERT_TRUE(reg.Add(PlannerSpec(
      "ompl_rrtconnect", "refuses its first search", real_spec->option_keys,
      [seeds](const Options& o, std::string* e) -> std::unique_ptr<Planner> {
        int seed = 0;
        if (!o.GetInt("seed", 1, &seed, e)) return nullptr;
        std::unique_ptr<Planner> real = BuiltinRegistry().Create("ompl_rrtconnect", o, e);
        if (!real) return nullptr;
        return std::make_unique<RefusesFirst>(std::move(real), seed, seeds);
      })));
  Options o;  // the pose descent's stall of ExpectEscapeSolves, hybrid_attempts left at its default
  o.Set("attraction", "pose");
  o.Set("repulsion", "gradient");
  o.Set("joint_fade_radius", "2");
  o.Set("escape", "hybrid_rrtconnect");
  o.Set("seed", "5");
  std::unique_ptr<Planner> pf = reg.Create("potential_field", o, &error);
  ASSERT_TRUE(pf) << error;
  const PlanResult two = pf->Solve(problem, Termination());
  EXPECT_EQ(two.status, Status::kSuccess) << two.message;
  EXPECT_NE(two.message.find("(search 2)"), std::string::npos) << two.message;
  EXPECT_EQ(*seeds, (std::vector<int>{5, 5 + 7919}));

  seeds->clear();
  o.Set("hybrid_attempts", "1");
  pf = reg.Create("potential_field", o, &error);
  ASSERT_TRUE(pf) << error;
  const PlanResult one = pf->Solve(problem, Termination());
  EXPECT_NE(one.status, Status::kSuccess);
  EXPECT_NE(one.message.find("refused on purpose"), std::string::npos) << one.message;
  EXPECT_EQ(*seeds, std::vector<int>{5});
}

// ompl_rrtconnect's option iterations: the search stops after that many evaluations of its termination
// condition, says so, and gives the same path however slow the clock polls are (seed 2 case 14 needs more).
TEST(HardFamilies, OmplIterationsOptionIsADeterministicBudget) {
  const Scenario sc = ArmCase(14, 2);
  std::string error;
  const PlanningProblem problem = MakeProblem(sc, &error);
  ASSERT_TRUE(error.empty()) << error;
  Options o;
  o.Set("iterations", "3000");
  o.Set("time_s", "60");
  std::unique_ptr<Planner> rrt = BuiltinRegistry().Create("ompl_rrtconnect", o, &error);
  ASSERT_TRUE(rrt) << error;
  const PlanResult fast = rrt->Solve(problem, Termination());
  ASSERT_EQ(fast.status, Status::kNotConverged) << fast.message;
  EXPECT_NE(fast.message.find("stopped by the iteration budget (3000 evaluations"), std::string::npos) << fast.message;
  const PlanResult slow = rrt->Solve(problem, SlowedTermination(100));
  EXPECT_EQ(slow.message, fast.message);
  ASSERT_EQ(slow.poses_Y.size(), fast.poses_Y.size());
  for (size_t k = 0; k < fast.poses_Y.size(); ++k) ASSERT_EQ(slow.poses_Y[k], fast.poses_Y[k]) << "pose " << k;
  o.Set("iterations", "-1");
  EXPECT_FALSE(BuiltinRegistry().Create("ompl_rrtconnect", o, &error));
  EXPECT_NE(error.find("iterations"), std::string::npos) << error;
}

// The invariant of every escape: a success never has a planned point outside the image or a planned joint
// outside its range, over generated cases of four families (seed 7) and several escape seeds.
TEST(HardFamilies, NoEscapeSucceedsOutsideTheImageOrTheJointRanges) {
  int successes = 0, escaped = 0;
  for (const std::string family : {"given_displacement", "border_start", "large_rotation", "arm_workspace"}) {
    const int n = family == "arm_workspace" ? 6 : 4;
    const FamilyConfig c = HardFamily(family, n);
    for (int i = 0; i < n; ++i) {
      Scenario sc;
      std::string error;
      ASSERT_TRUE(LoadScenarioFromString(HardCase(c, i), GeneratedCaseName(c, i), {}, &sc, &error)) << error;
      for (const std::string escape : {"random_walk", "virtual_goal", "hybrid_rrtconnect"}) {
        for (const std::string repulsion : {"pseudo_inverse", "gradient"}) {
          const std::string seed = std::to_string(1 + (i % 3));
          const RunOutput out = HardRun(sc, {{"attraction", "pose"}, {"repulsion", repulsion}, {"escape", escape},
                                             {"seed", seed}, {"joint_fade_radius", "2"}});  // the pose descent's escapes
          if (out.plan.status != Status::kSuccess) continue;
          ++successes;
          escaped += out.plan.message.find("route: ") != std::string::npos ? 1 : 0;
          EXPECT_GE(out.summary.planned_min_margin_px, 0.0) << sc.name << " " << escape << " " << repulsion;
          if (sc.has_robot) {
            EXPECT_GE(out.summary.planned_min_joint_margin, 0.0) << sc.name << " " << escape << " " << repulsion;
          }
        }
      }
    }
  }
  EXPECT_GT(successes, 0);
  EXPECT_GT(escaped, 0);
}

// Joint-space attraction (docs/potential_field.md, "Joint-space attraction"): the three forces are minus the
// gradients in x = q' of V_x = 1/2 ||x - x*||^2, V_s (the image barrier through L' J D^{-1}) and V_q, checked
// against central differences on an arm_workspace case with both bands wide enough to act at the start.
TEST(HardFamilies, JointAttractionForcesAreMinusTheGradientsInTheNormalisedJoints) {
  const Scenario sc = ArmCase(0);
  std::string error;
  const PlanningProblem p = MakeProblem(sc, &error);
  ASSERT_TRUE(error.empty()) << error;
  PotentialFieldOptions opt;
  opt.alpha_px = 200.0;        // every point in the image band at the start
  opt.joint_influence = 0.45;  // every joint in its band
  const Pose desired_T_base = p.base_T_desired.Inverse();
  const RobotModel& robot = *p.robot;
  Joints x_goal;
  ASSERT_TRUE(JointGoal(p, opt, &x_goal, &error)) << error;
  x_goal = robot.Normalise(x_goal);
  const Joints q = p.q_initial;
  JointForceTerms at;
  ComputeJointForces(p, opt, desired_T_base, q, x_goal, true, true, &at);
  ASSERT_GT(at.V_s, 0.0);
  ASSERT_GT(at.V_q, 0.0);
  const Vector6d D = robot.NormaliseScale();
  const double h = 1e-6;
  Vector6d grad_att, grad_s, grad_q;
  for (int i = 0; i < 6; ++i) {
    Joints dq = Joints::Zero();
    dq(i) = h / D(i);  // a step of h in x_i
    JointForceTerms plus, minus;
    ComputeJointForces(p, opt, desired_T_base, q + dq, x_goal, true, true, &plus);
    ComputeJointForces(p, opt, desired_T_base, q - dq, x_goal, true, true, &minus);
    const Joints xp = robot.Normalise(q + dq), xm = robot.Normalise(q - dq);
    grad_att(i) = (0.5 * (xp - x_goal).squaredNorm() - 0.5 * (xm - x_goal).squaredNorm()) / (2 * h);
    grad_s(i) = (plus.V_s - minus.V_s) / (2 * h);
    grad_q(i) = (plus.V_q - minus.V_q) / (2 * h);
  }
  EXPECT_LT((at.attractive + grad_att).norm(), 1e-6 * grad_att.norm());
  EXPECT_LT((at.visibility + grad_s).norm(), 1e-5 * grad_s.norm()) << at.visibility.transpose() << " / " << -grad_s.transpose();
  EXPECT_LT((at.joints + grad_q).norm(), 1e-5 * grad_q.norm()) << at.joints.transpose() << " / " << -grad_q.transpose();
  // The goal configuration gives the desired pose and lies on the start's side of every singularity.
  Joints q_goal;
  ASSERT_TRUE(JointGoal(p, opt, &q_goal, &error)) << error;
  EXPECT_LT(PoseToY(desired_T_base * robot.CameraPose(q_goal)).norm(), 1e-8);
  EXPECT_GT(robot.CameraJacobian(q_goal).determinant() * robot.CameraJacobian(p.q_initial).determinant(), 0.0);
}

// Case 0 of the shipped arm_workspace suite (seed 1): the pose descent (gradient, fade, no escape) stalls against
// the joint wall; the joint descent alone reaches the goal, keeps every planned point inside the image and every
// planned joint inside its range, and gives the same plan twice.
TEST(HardFamilies, JointAttractionSolvesACaseThePoseDescentStallsOn) {
  const Scenario sc = ArmCase(0);
  const RunOutput stalled = HardRun(sc, {{"attraction", "pose"}, {"escape", "raise_gains"}});
  ASSERT_NE(stalled.plan.status, Status::kSuccess) << stalled.plan.message;
  const std::vector<std::pair<std::string, std::string>> joint = {{"attraction", "joint"}, {"escape", "raise_gains"}};
  const RunOutput solved = HardRun(sc, joint);
  ASSERT_EQ(solved.plan.status, Status::kSuccess) << solved.plan.message;
  EXPECT_EQ(solved.summary.status, Status::kSuccess) << solved.summary.message;
  EXPECT_NE(solved.plan.message.find("route: joint descent"), std::string::npos) << solved.plan.message;
  EXPECT_GE(solved.summary.planned_min_margin_px, 0.0);
  EXPECT_GE(solved.summary.planned_min_joint_margin, 0.0);
  EXPECT_EQ(solved.plan.poses_Y.back(), Vector6d::Zero());
  ASSERT_EQ(solved.plan.joints.size(), solved.plan.poses_Y.size());
  // The recorded poses are those of the recorded joints (forward kinematics), theta-u continuous.
  std::string error;
  const Pose desired_T_base = MakeProblem(sc, &error).base_T_desired.Inverse();
  for (size_t k = 0; k + 1 < solved.plan.poses_Y.size(); ++k) {
    const Pose a = desired_T_base * sc.robot.CameraPose(solved.plan.joints[k]);
    const Pose b = YToPose(solved.plan.poses_Y[k]);
    ASSERT_LT((a.t - b.t).norm() + (a.R - b.R).norm(), 1e-9) << "pose " << k;
    ASSERT_LT((solved.plan.poses_Y[k + 1] - solved.plan.poses_Y[k]).tail<3>().norm(), 0.5) << "pose " << k;
  }
  // The default (attraction auto) is the joint descent on this case.
  EXPECT_EQ(HardRun(sc, {{"escape", "raise_gains"}}).plan.message, solved.plan.message);
  const RunOutput again = HardRun(sc, joint);
  ASSERT_EQ(again.plan.poses_Y.size(), solved.plan.poses_Y.size());
  for (size_t k = 0; k < solved.plan.poses_Y.size(); ++k) {
    ASSERT_EQ(again.plan.poses_Y[k], solved.plan.poses_Y[k]) << "pose " << k;
    ASSERT_EQ(again.plan.joints[k], solved.plan.joints[k]) << "pose " << k;
  }
}

// Case 46 of the shipped arm_workspace suite (seed 1, viper850): the descent towards the goal configuration
// nearest the start stalls; the same goal pose at another turn of the flange roll (joint 6's range is 4 pi) is
// reached, and the route says so.
TEST(HardFamilies, JointAttractionTriesTheOtherTurnsOfTheGoal) {
  const Scenario sc = ArmCase(46);
  ASSERT_EQ(sc.robot.name(), "viper850");
  const RunOutput out = HardRun(sc, {{"attraction", "joint"}, {"escape", "raise_gains"}});
  ASSERT_EQ(out.plan.status, Status::kSuccess) << out.plan.message;
  EXPECT_NE(out.plan.message.find("goal turn 2"), std::string::npos) << out.plan.message;
  std::string error;
  const PlanningProblem p = MakeProblem(sc, &error);
  Joints nearest;
  ASSERT_TRUE(JointGoal(p, PotentialFieldOptions{}, &nearest, &error)) << error;
  const Joints reached = out.plan.joints.back();
  EXPECT_GT((reached - nearest).norm(), 6.0);  // another turn of a joint ...
  for (int i = 0; i < 6; ++i) {  // ... and only that: every joint the same up to multiples of 2 pi
    const double turns = (reached(i) - nearest(i)) / 6.283185307179586;
    EXPECT_LT(std::abs(turns - std::round(turns)), 1e-9) << "joint " << i + 1;
  }
  EXPECT_EQ(out.plan.poses_Y.back(), Vector6d::Zero());
  EXPECT_GE(out.summary.planned_min_margin_px, 0.0);
  EXPECT_GE(out.summary.planned_min_joint_margin, 0.0);
}

// The invariant over many seeded cases (seed 7, the first 40, both arms): a joint-descent success never has a
// planned point outside the image or a planned joint outside its range; a failure is one of the escapable
// statuses (never an exception, never invalid_input).
TEST(HardFamilies, JointAttractionNeverSucceedsOutsideTheImageOrTheJointRanges) {
  const int n = 40;
  const FamilyConfig c = HardFamily("arm_workspace", n);
  int successes = 0;
  for (int i = 0; i < n; ++i) {
    Scenario sc;
    std::string error;
    ASSERT_TRUE(LoadScenarioFromString(HardCase(c, i), GeneratedCaseName(c, i), {}, &sc, &error)) << error;
    const RunOutput out = HardRun(sc, {{"attraction", "joint"}, {"escape", "raise_gains"}});
    EXPECT_NE(out.plan.status, Status::kInvalidInput) << sc.name << ": " << out.plan.message;
    if (out.plan.status != Status::kSuccess) continue;
    ++successes;
    EXPECT_GE(out.summary.planned_min_margin_px, 0.0) << sc.name;
    EXPECT_GE(out.summary.planned_min_joint_margin, 0.0) << sc.name;
    // Every planned configuration within the limits and on the start's side of every singularity (the full
    // determinant at every pose; the planner computes it only where the Hadamard ratio is below 0.1).
    const double start_det = sc.robot.CameraJacobian(sc.q_initial).determinant();
    for (const Joints& q : out.plan.joints) {
      ASSERT_TRUE(sc.robot.WithinLimits(q)) << sc.name;
      ASSERT_GT(sc.robot.CameraJacobian(q).determinant() * start_det, 0.0) << sc.name;
    }
  }
  EXPECT_GE(successes, n / 2);
}

// attraction auto is the pose descent wherever the joint one does not apply: no arm (the same plan as
// attraction: pose, bit for bit), chi = 0 (the paper's visibility-only run), and preset: paper.
TEST(HardFamilies, AutoAttractionIsThePoseDescentWithoutAnArm) {
  const FamilyConfig c = HardFamily("given_displacement", 3);
  for (int i = 0; i < 3; ++i) {
    Scenario sc;
    std::string error;
    ASSERT_TRUE(LoadScenarioFromString(HardCase(c, i), GeneratedCaseName(c, i), {}, &sc, &error)) << error;
    const RunOutput a = HardRun(sc, {{"escape", "raise_gains"}});
    const RunOutput b = HardRun(sc, {{"escape", "raise_gains"}, {"attraction", "pose"}});
    EXPECT_EQ(a.plan.status, b.plan.status);
    EXPECT_EQ(a.plan.message, b.plan.message);
    ASSERT_EQ(a.plan.poses_Y.size(), b.plan.poses_Y.size());
    for (size_t k = 0; k < a.plan.poses_Y.size(); ++k) ASSERT_EQ(a.plan.poses_Y[k], b.plan.poses_Y[k]) << "pose " << k;
  }
  const Scenario arm = ArmCase(0);
  std::string error;
  const PlanningProblem p = MakeProblem(arm, &error);
  PotentialFieldOptions o;
  EXPECT_TRUE(UsesJointAttraction(o, p));
  o.chi = 0.0;
  EXPECT_FALSE(UsesJointAttraction(o, p));
  EXPECT_FALSE(UsesJointAttraction(PotentialFieldOptions::WithPreset(Preset::kPaper), p));
  PlanningProblem free = p;
  free.robot = nullptr;
  EXPECT_FALSE(UsesJointAttraction(PotentialFieldOptions{}, free));
}

// bench/scenarios/arm/visibility_hits_joint_limit.yaml (the paper's Figs. 20-21): the straight path leaves the
// image; visibility alone (chi = 0) acts, keeps every point inside and bends the path, and still takes a joint
// out of its range; the default configuration keeps both.
TEST(ArmScenarios, VisibilityAloneActsAndStillHitsAJointLimit) {
  Scenario sc;
  std::string error;
  ASSERT_TRUE(LoadScenario(SourcePath("bench/scenarios/arm/visibility_hits_joint_limit.yaml"), {}, &sc, &error))
      << error;
  RunOutput straight;
  ASSERT_TRUE(RunScenario(sc, BuiltinRegistry(), "straight_line", &straight, &error)) << error;
  EXPECT_LT(straight.summary.planned_min_margin_px, 0.0);
  const RunOutput vis =
      HardRun(sc, {{"chi", "0"}, {"repulsion", "pseudo_inverse"}, {"escape", "raise_gains"}, {"joint_fade_radius", "0"}});
  ASSERT_EQ(vis.plan.status, Status::kSuccess) << vis.plan.message;
  EXPECT_GT(vis.summary.planned_min_margin_px, 0.0);
  EXPECT_LT(vis.summary.planned_min_margin_px, 40.0);  // inside the band (alpha_px 40): the force acted
  double largest_visibility_force = 0.0;
  for (const auto& f : vis.plan.force_visibility) largest_visibility_force = std::max(largest_visibility_force, f.norm());
  EXPECT_GT(largest_visibility_force, 0.0);  // the visibility force acted
  EXPECT_LT(vis.summary.planned_min_joint_margin, 0.0);  // and a joint still left its range
  EXPECT_NE(vis.summary.status, Status::kSuccess);
  const RunOutput both = HardRun(sc, {});
  EXPECT_EQ(both.summary.status, Status::kSuccess) << both.summary.message;
  EXPECT_GE(both.summary.planned_min_margin_px, 0.0);
  EXPECT_GE(both.summary.planned_min_joint_margin, 0.0);
}

}  // namespace
}  // namespace vsplan
