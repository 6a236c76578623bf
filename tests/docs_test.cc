// The docs say what the code does: the lists and tables of docs/ that can be checked against the code are.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "bench/csv.h"
#include "bench/suite.h"
#include "bench/writers.h"
#include "core/metrics.h"
#include "pipeline/run.h"
#include "test_util.h"

namespace vsplan {
namespace {

namespace fs = std::filesystem;
using testing_util::SourcePath;

std::string Slurp(const std::string& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// The text of `doc` from the first line holding `from` to the next line starting with `until` (or the end).
std::string Section(const std::string& doc, const std::string& from, const std::string& until) {
  const size_t a = doc.find(from);
  if (a == std::string::npos) return "";
  const size_t b = doc.find("\n" + until, a + from.size());
  return doc.substr(a, b == std::string::npos ? std::string::npos : b - a);
}

// Successes per planner of a committed runs.csv: key "planner" for the planner's only configuration of the
// suite (or its configuration without options, when it has several), "planner:options" for each.
std::map<std::string, int> CommittedSuccesses(const std::string& runs_csv) {
  std::ifstream f(SourcePath(runs_csv));
  std::map<std::string, int> by_config;
  std::map<std::string, std::set<std::string>> options_of;
  std::string line;
  std::vector<std::string> cells;
  if (!std::getline(f, line) || !CsvSplit(line, &cells)) return {};
  const auto col = [&](const std::string& name) {
    return static_cast<size_t>(std::find(cells.begin(), cells.end(), name) - cells.begin());
  };
  const size_t planner = col("planner"), options = col("options"), status = col("status"), n = cells.size();
  while (std::getline(f, line)) {
    if (!CsvSplit(line, &cells) || cells.size() != n) return {};
    const std::string config = cells[planner] + ":" + cells[options];
    options_of[cells[planner]].insert(cells[options]);
    by_config[config] += cells[status] == "success" ? 1 : 0;
  }
  std::map<std::string, int> out = by_config;
  for (const auto& [p, opts] : options_of) {
    if (opts.size() == 1) out[p] = by_config[p + ":" + *opts.begin()];
    else if (opts.count("")) out[p] = by_config[p + ":"];
  }
  return out;
}

// The text with every run of white space (line breaks included) as one space.
std::string Flat(const std::string& text) {
  std::string out;
  for (char c : text) {
    const bool space = c == ' ' || c == '\n' || c == '\t';
    if (space && (out.empty() || out.back() == ' ')) continue;
    out += space ? ' ' : c;
  }
  return out;
}

// The hard-family success counts that README.md, docs/bench.md and results/bench/hard_seed2026/README.md quote
// are those of the committed results: a regeneration that moves one fails here until the text follows.
TEST(Docs, HardFamilyCountsAreTheCommittedResults) {
  const std::vector<std::string> families = {"given_displacement", "large_rotation", "border_start",
                                             "unknown_calibrated", "arm_workspace"};
  std::map<std::string, std::map<std::string, int>> seed1, seed2026;
  for (const auto& f : families) {
    seed1[f] = CommittedSuccesses("results/bench/hard/" + f + "/runs.csv");
    seed2026[f] = CommittedSuccesses("results/bench/hard_seed2026/" + f + "/runs.csv");
    ASSERT_FALSE(seed1[f].empty() || seed2026[f].empty()) << f;
  }
  const auto num = [](int v) { return std::to_string(v); };
  const std::string readme = Flat(Slurp(SourcePath("README.md")));
  const auto& uc = seed1["unknown_calibrated"];
  const auto& aw = seed1["arm_workspace"];
  for (const std::string& quote :
       {num(uc.at("potential_field")) + "/500 of unknown_calibrated (OMPL " + num(uc.at("ompl_rrtconnect")) +
            ", NLopt " + num(uc.at("nlopt_slsqp")),
        num(aw.at("potential_field")) + "/500 of arm_workspace (OMPL RRTConnect " + num(aw.at("ompl_rrtconnect")) +
            "/500"}) {
    EXPECT_NE(readme.find(quote), std::string::npos) << "README.md should say: " << quote;
  }
  std::string hold;  // "200, 200, 200, 187 and 192 of 200"
  for (size_t i = 0; i < families.size(); ++i) {
    hold += (i == 0 ? "" : i + 1 == families.size() ? " and " : ", ") + num(seed2026[families[i]].at("potential_field"));
  }
  EXPECT_NE(readme.find("the rates hold: " + hold + " of 200"), std::string::npos) << hold;
  const std::string bench = Flat(Slurp(SourcePath("docs/bench.md")));
  const std::string seed_readme = Flat(Slurp(SourcePath("results/bench/hard_seed2026/README.md")));
  for (const auto& f : families) {
    const auto& a = seed1[f];
    const std::string quote = f + " " + num(a.at("potential_field")) + " / " +
                              num(a.at("potential_field:preset=paper")) + " / " + num(a.at("ompl_rrtconnect"));
    EXPECT_NE(bench.find(quote), std::string::npos) << "docs/bench.md should say: " << quote;
    const auto& b = seed2026[f];
    const std::string line = "- " + f + " " + num(b.at("potential_field")) + " / " + num(b.at("ompl_rrtconnect")) +
                             " / " + num(b.at("potential_field:preset=paper")) + " (";
    EXPECT_NE(seed_readme.find(line), std::string::npos) << "results/bench/hard_seed2026/README.md: " << line;
  }
  // "ibvs_classic: 3.5, 15.5, 18.5, 34.0 and 0.0 % (seed 1: 4.0, 17.8, 14.2, 34.8, 1.0 %)"
  const auto percents = [&](std::map<std::string, std::map<std::string, int>>& counts, int cases, const char* last) {
    std::string out;
    for (size_t i = 0; i < families.size(); ++i) {
      char cell[16];
      std::snprintf(cell, sizeof cell, "%.1f", 100.0 * counts[families[i]].at("ibvs_classic") / cases);
      out += (i == 0 ? "" : i + 1 == families.size() ? last : ", ") + std::string(cell);
    }
    return out;
  };
  const std::string ibvs = "ibvs_classic: " + percents(seed2026, 200, " and ") + " % (seed 1: " +
                           percents(seed1, 500, ", ") + " %)";
  EXPECT_NE(seed_readme.find(ibvs), std::string::npos) << "results/bench/hard_seed2026/README.md should say: " << ibvs;
}

// The `"status": "..."` of a committed summary.json.
std::string CommittedStatus(const std::string& summary_json) {
  const std::string text = Slurp(SourcePath(summary_json));
  std::smatch m;
  return std::regex_search(text, m, std::regex("\"status\": \"([a-z_]+)\"")) ? m[1].str() : "";
}

// README.md's status paragraph on the unknown-target paper runs (results/paper_runs/): which of the four with
// calibration errors the paper's form loses to a local minimum, and the default succeeding on all six.
TEST(Docs, ReadmePaperRunStatusesAreTheCommittedOnes) {
  const std::string readme = Flat(Slurp(SourcePath("README.md")));
  int default_successes = 0;
  std::vector<std::string> paper_not_stalled;
  int paper_stalled = 0;
  for (const char* target : {"planar", "nonplanar"}) {
    for (const char* calibration : {"correct", "coarse", "bad"}) {
      const std::string s = std::string("unknown_") + target + "_" + calibration;
      const std::string def = CommittedStatus("results/paper_runs/" + s + "/potential_field/summary.json");
      ASSERT_FALSE(def.empty()) << s;
      default_successes += def == "success" ? 1 : 0;
      if (std::string(calibration) == "correct") continue;
      const std::string paper = CommittedStatus("results/paper_runs/" + s + "/paper_form/summary.json");
      ASSERT_FALSE(paper.empty()) << s;
      if (paper == "local_minimum") {
        ++paper_stalled;
      } else {
        paper_not_stalled.push_back(s);
      }
    }
  }
  EXPECT_EQ(default_successes, 6) << "README.md says the default succeeds on all six";
  ASSERT_EQ(paper_stalled, 3) << "README.md says three of the four";
  const std::string quote = "ends in `local_minimum` on three of the four with calibration errors (" +
                            paper_not_stalled[0] + " succeeds); the default succeeds on all six";
  EXPECT_NE(readme.find(quote), std::string::npos) << "README.md should say: " << quote;
}

// docs/cli.md, `vsplan list planners`: the names it lists are the registry's (plugins aside).
TEST(Docs, CliListsEveryRegisteredPlanner) {
  const std::string section = Section(Slurp(SourcePath("docs/cli.md")), "## `vsplan list planners", "## ");
  ASSERT_FALSE(section.empty());
  const std::string list = section.substr(0, section.find("plus any loaded with"));
  std::set<std::string> documented;
  const std::regex name("`([a-z_0-9]+)`");
  for (auto it = std::sregex_iterator(list.begin(), list.end(), name); it != std::sregex_iterator(); ++it) {
    documented.insert((*it)[1]);
  }
  documented.erase("planners");
  const std::vector<std::string> names = BuiltinRegistry().Names();
  EXPECT_EQ(documented, std::set<std::string>(names.begin(), names.end()));
}

// docs/bench.md's table of shipped suites: the case counts are those the suites expand to.
TEST(Docs, BenchCaseCountsAreTheSuites) {
  const std::string doc = Slurp(SourcePath("docs/bench.md"));
  const std::regex row("\\n\\| `([a-z/A-Z]+)\\.yaml` \\| ([0-9]+)( each)? \\|");
  int checked = 0;
  for (auto it = std::sregex_iterator(doc.begin(), doc.end(), row); it != std::sregex_iterator(); ++it) {
    const std::string stem = (*it)[1];
    const long documented = std::stol((*it)[2]);
    std::vector<std::string> files;
    if (stem == "hard/FAMILY") {
      for (const auto& e : fs::directory_iterator(SourcePath("bench/suites/hard"))) files.push_back(e.path().string());
    } else {
      files.push_back(SourcePath("bench/suites/" + stem + ".yaml"));
    }
    ASSERT_FALSE(files.empty()) << stem;
    for (const auto& f : files) {
      Suite s;
      std::string error;
      ASSERT_TRUE(LoadSuite(f, BuiltinRegistry(), &s, &error)) << error;
      EXPECT_EQ(CaseCount(s), documented) << f;
      ++checked;
    }
  }
  EXPECT_GE(checked, 5);  // smoke, paper, random, robustness and the hard suites
  for (const auto& e : fs::directory_iterator(SourcePath("bench/suites"))) {
    if (e.path().extension() == ".yaml") {
      EXPECT_NE(doc.find("| `" + e.path().filename().string() + "` |"), std::string::npos) << e.path();
    }
  }
}

// A column as docs/outputs.md writes it: its first index 1 (u7_px -> u1_px, q3_norm -> q1_norm, Fa4 -> Fa1).
std::string Canonical(const std::string& column) {
  static const std::regex index("[0-9]+");
  return std::regex_replace(column, index, "1", std::regex_constants::format_first_only);
}

void ExpectColumnsDocumented(const std::string& header, const std::string& section, const std::string& file,
                             bool indexed = true) {
  ASSERT_FALSE(section.empty()) << file;
  std::stringstream cols(header);
  std::string c;
  int n = 0;
  while (std::getline(cols, c, ',')) {
    const std::string want = indexed ? Canonical(c) : c;
    const std::regex token("[`,.]" + want + "[`,.]");
    EXPECT_TRUE(std::regex_search(section, token)) << file << ": column " << c << " (" << want
                                                   << ") is not in docs/outputs.md";
    ++n;
  }
  EXPECT_GE(n, indexed ? 10 : 5) << header;
}

// docs/outputs.md's tables of plan.csv, trajectory.csv and camera.csv name every column the writers write (with a robot,
// so that the joint columns are there).
TEST(Docs, OutputsListEveryColumnOfPlanAndTrajectory) {
  const Scenario sc = testing_util::LoadPaperScenario("joint_limits");
  RunOutput run;
  std::string error;
  ASSERT_TRUE(RunScenario(sc, BuiltinRegistry(), "", &run, &error)) << error;
  ASSERT_FALSE(run.plan.joints.empty());
  const fs::path dir = fs::temp_directory_path() / ("vsplan_docs_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  ASSERT_TRUE(WritePlanCsv(run, &sc.robot, (dir / "plan.csv").string(), &error)) << error;
  ASSERT_TRUE(WriteTrajectoryCsv(run, &sc.robot, (dir / "trajectory.csv").string(), &error)) << error;
  const std::string doc = Slurp(SourcePath("docs/outputs.md"));
  for (const char* file : {"plan.csv", "trajectory.csv"}) {
    std::ifstream in(dir / file);
    std::string header;
    std::getline(in, header);
    ExpectColumnsDocumented(header, Section(doc, std::string("**`") + file + "`**", "**`"), file);
  }
  ASSERT_TRUE(WriteCameraCsv(sc, (dir / "camera.csv").string(), &error)) << error;
  std::ifstream cam(dir / "camera.csv");
  std::string header;
  std::getline(cam, header);
  ExpectColumnsDocumented(header, Section(doc, "**`camera.csv`**", "## "), "camera.csv", false);
  fs::remove_all(dir);
  EXPECT_NE(Section(doc, "**`trajectory.csv`**", "**`").find("real_vx_mps"), std::string::npos);
}

// Every metric of summary.json is in docs/outputs.md's pointer and docs/metrics.md (the metric table itself
// is checked by bench_test's MetricSpecs test, max_twist_error included).
TEST(Docs, MetricsIncludeMaxTwistError) {
  const auto columns = RunSummary().Columns();
  EXPECT_TRUE(std::any_of(columns.begin(), columns.end(), [](const auto& kv) { return kv.first == "max_twist_error"; }));
  EXPECT_NE(Slurp(SourcePath("docs/metrics.md")).find("| `max_twist_error` |"), std::string::npos);
}

// Pointers from the code to docs/ lead to files that exist.
TEST(Docs, PointersFromHeadersExist) {
  const std::regex ref("docs/([a-z_]+\\.md)");
  for (const char* dir : {"core", "bench", "pipeline", "planners", "estimators"}) {
    for (const auto& e : fs::recursive_directory_iterator(SourcePath(dir))) {
      const std::string ext = e.path().extension().string();
      if (ext != ".h" && ext != ".cc") continue;
      const std::string text = Slurp(e.path().string());
      for (auto it = std::sregex_iterator(text.begin(), text.end(), ref); it != std::sregex_iterator(); ++it) {
        EXPECT_TRUE(fs::exists(SourcePath("docs/" + std::string((*it)[1])))) << e.path() << " points to docs/" << (*it)[1];
      }
    }
  }
}

// The notebooks (notebooks_export/*.ipynb) read only CSV files and take the image size from camera.csv, not a
// hard-coded 640 x 480.
TEST(Docs, NotebooksReadOnlyCsvAndNoFixedImageSize) {
  int notebooks = 0;
  for (const auto& e : fs::directory_iterator(SourcePath("notebooks_export"))) {
    if (e.path().extension() != ".ipynb") continue;
    ++notebooks;
    const std::string text = Slurp(e.path().string());
    // the code as it is stored: JSON strings, so look for the calls themselves
    const std::regex read("read_[a-z]+\\(|open\\(|np\\.load|loadtxt");
    int reads = 0;
    for (auto it = std::sregex_iterator(text.begin(), text.end(), read); it != std::sregex_iterator(); ++it, ++reads) {
      EXPECT_EQ((*it).str(), "read_csv(") << e.path() << ": " << text.substr((*it).position(), 60);
    }
    EXPECT_GT(reads, 0) << e.path();
    EXPECT_EQ(text.find("640, 480"), std::string::npos) << e.path();
  }
  EXPECT_EQ(notebooks, 2);
  EXPECT_NE(Slurp(SourcePath("notebooks_export/run_figures.ipynb")).find("camera.csv"), std::string::npos);
}

}  // namespace
}  // namespace vsplan
