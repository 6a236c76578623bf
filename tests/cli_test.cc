// The command line as a user meets it: exit codes, one-line messages, outputs written whole or not at all.
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "bench/generate.h"
#include "core/log.h"
#include "core/planner.h"
#include "test_util.h"

namespace vsplan {
namespace {

namespace fs = std::filesystem;

struct Result {
  int code;
  std::string out, err;
};

std::string Slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("vsplan_cli_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // `env`: variables for the command, e.g. "VSPLAN_MODULE_DIR=/x".
  Result Vsplan(const std::string& args, const std::string& env = "") {
    const std::string cmd = (env.empty() ? "" : env + " ") + std::string(VSPLAN_BINARY) + " " + args + " > " + (dir_ / "stdout").string() + " 2> " +
                            (dir_ / "stderr").string();
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, Slurp(dir_ / "stdout"), Slurp(dir_ / "stderr")};
  }

  // known_planar with one line replaced (or appended when `from` is empty).
  fs::path Variant(const std::string& name, const std::string& from, const std::string& to) {
    std::string text = Slurp(testing_util::SourcePath("bench/scenarios/paper/known_planar.yaml"));
    if (from.empty()) {
      text += to + "\n";
    } else {
      const size_t at = text.find(from);
      EXPECT_NE(at, std::string::npos) << from;
      text.replace(at, from.size(), to);
    }
    const fs::path p = dir_ / (name + ".yaml");
    std::ofstream(p) << text;
    return p;
  }

  void ExpectBadInput(const fs::path& scenario, const std::string& mention, const std::string& extra = "") {
    const fs::path out = dir_ / "out";
    const Result r = Vsplan("run " + scenario.string() + " " + extra + " --out " + out.string());
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(scenario.string()), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(mention), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(out));
    for (const auto& e : fs::directory_iterator(dir_)) {
      EXPECT_EQ(e.path().filename().string().find("out.tmp"), std::string::npos) << "left behind: " << e.path();
    }
  }

  fs::path dir_;
};

// ---- --out never deletes what vsplan did not write (docs/cli.md, "Output folders") ----

// The reproducer: a folder holding the scenario and a file of the user's, given as `--out .`.
TEST_F(Cli, OutDotIsRefusedAndNothingIsDeleted) {
  const fs::path x = dir_ / "x";
  fs::create_directories(x);
  fs::copy_file(testing_util::SourcePath("bench/scenarios/paper/known_planar.yaml"), x / "s.yaml");
  std::ofstream(x / "keep") << "";
  for (const char* out : {".", "..", "./", "../x"}) {
    const std::string cmd = "cd " + x.string() + " && " + VSPLAN_BINARY + " run s.yaml --out " + out + " > " +
                            (dir_ / "stdout").string() + " 2> " + (dir_ / "stderr").string();
    const int status = std::system(cmd.c_str());
    EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 2) << out;
    const std::string err = Slurp(dir_ / "stderr");
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_TRUE(fs::exists(x / "keep")) << out;
    EXPECT_TRUE(fs::exists(x / "s.yaml")) << out;
  }
  EXPECT_FALSE(fs::exists(x / "summary.json"));
}

TEST_F(Cli, OutIsNeverAFileRootHomeOrASymlink) {
  const std::string sc = testing_util::SourcePath("bench/scenarios/paper/known_planar.yaml");
  const fs::path file = dir_ / "some_file";
  std::ofstream(file) << "mine\n";
  Result r = Vsplan("run " + sc + " --out " + file.string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("not a folder"), std::string::npos) << r.err;
  EXPECT_EQ(Slurp(file), "mine\n");
  r = Vsplan("run " + sc + " --out /");
  EXPECT_EQ(r.code, 2) << r.err;
  // $HOME: a stand-in home folder with a file in it.
  const fs::path home = dir_ / "home";
  fs::create_directories(home);
  std::ofstream(home / ".profile") << "x\n";
  r = Vsplan("run " + sc + " --out " + home.string());  // refused: not vsplan's (and it is not HOME here)
  EXPECT_EQ(r.code, 2);
  const std::string cmd = "HOME=" + home.string() + " " + VSPLAN_BINARY + " run " + sc + " --out " + home.string() +
                          " > /dev/null 2> " + (dir_ / "stderr").string();
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 2);
  EXPECT_NE(Slurp(dir_ / "stderr").find("home folder"), std::string::npos) << Slurp(dir_ / "stderr");
  EXPECT_TRUE(fs::exists(home / ".profile"));
  // A symbolic link to a folder of vsplan's own: refused (the link would be replaced, not the folder).
  const fs::path real = dir_ / "real";
  ASSERT_EQ(Vsplan("run " + sc + " --out " + real.string()).code, 0);
  fs::create_directory_symlink(real, dir_ / "link");
  r = Vsplan("run " + sc + " --out " + (dir_ / "link").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("symbolic link"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_symlink(dir_ / "link"));
}

// Its own previous output is replaced; once a user adds a file to it, it is not.
TEST_F(Cli, OutReplacesOnlyAPreviousRunOutput) {
  const std::string sc = testing_util::SourcePath("bench/scenarios/paper/known_planar.yaml");
  const fs::path out = dir_ / "o";
  ASSERT_EQ(Vsplan("run " + sc + " --out " + out.string()).code, 0);
  EXPECT_TRUE(fs::exists(out / ".vsplan-output"));
  Result r = Vsplan("run " + sc + " --planner straight_line --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(Slurp(out / "summary.json").find("straight_line"), std::string::npos);
  std::ofstream(out / "notes.txt") << "my notes\n";
  r = Vsplan("run " + sc + " --out " + out.string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("notes.txt"), std::string::npos) << r.err;
  EXPECT_EQ(Slurp(out / "notes.txt"), "my notes\n");
  EXPECT_NE(Slurp(out / "summary.json").find("straight_line"), std::string::npos);
  // An empty folder is fine; a bench folder is not a run folder.
  fs::create_directories(dir_ / "empty");
  EXPECT_EQ(Vsplan("run " + sc + " --out " + (dir_ / "empty").string()).code, 0);
  fs::create_directories(dir_ / "b");
  std::ofstream(dir_ / "b" / ".vsplan-output") << "{\"vsplan_output\": \"bench\"}\n";
  r = Vsplan("run " + sc + " --out " + (dir_ / "b").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("vsplan bench"), std::string::npos) << r.err;
}

// Issue 25, finding 1: `--out nothere/..` names a folder that does not exist, but resolves to the current
// folder, which the replacement used to empty. Every check is on the resolved folder, the one written.
TEST_F(Cli, OutResolvingToTheCurrentFolderAParentOrHomeIsRefused) {
  const fs::path x = dir_ / "x";
  fs::create_directories(x / "thesis");
  fs::copy_file(testing_util::SourcePath("bench/scenarios/paper/known_planar.yaml"), x / "s.yaml");
  std::ofstream(x / "thesis" / "ch1.tex") << "chapter one\n";
  const fs::path home = dir_ / "home";
  fs::create_directories(home);
  std::ofstream(home / ".profile") << "x\n";
  for (const std::string& out : std::vector<std::string>{"nothere/..", "nothere/../", "new/../..", "a/b/../../.",
                                                         home.string() + "/nothere/.."}) {
    const std::string cmd = "cd " + x.string() + " && HOME=" + home.string() + " " + VSPLAN_BINARY +
                            " run s.yaml --out " + out + " > " + (dir_ / "stdout").string() + " 2> " +
                            (dir_ / "stderr").string();
    const int status = std::system(cmd.c_str());
    EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 2) << out;
    const std::string err = Slurp(dir_ / "stderr");
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_NE(err.find(out == home.string() + "/nothere/.." ? "home folder" : "current folder or one of its parents"),
              std::string::npos)
        << out << ": " << err;
    EXPECT_EQ(Slurp(x / "thesis" / "ch1.tex"), "chapter one\n") << out;
    EXPECT_TRUE(fs::exists(x / "s.yaml")) << out;
    EXPECT_EQ(Slurp(home / ".profile"), "x\n") << out;
    EXPECT_TRUE(fs::exists(dir_ / "x")) << out;
  }
  EXPECT_FALSE(fs::exists(x / "summary.json"));
  EXPECT_FALSE(fs::exists(dir_ / "summary.json"));
  // A folder through a missing one is the folder itself: a previous run output there is still replaced.
  ASSERT_EQ(Vsplan("run " + (x / "s.yaml").string() + " --out " + (dir_ / "o").string()).code, 0);
  const Result again = Vsplan("run " + (x / "s.yaml").string() + " --out " + (dir_ / "o" / "nothere" / "..").string());
  EXPECT_EQ(again.code, 0) << again.err;
  EXPECT_TRUE(fs::exists(dir_ / "o" / "summary.json"));
  EXPECT_FALSE(fs::exists(dir_ / "o" / "nothere"));
}

// Issue 25, finding 7: vsplan's temporaries are `NAME.vsplan-tmp-PID`; a user's `plan.csv.tmp-mine` is the
// user's file, and a run folder holding it is refused, not replaced with the file removed.
TEST_F(Cli, AUserFileNamedLikeAnOldTemporaryIsNeverRemoved) {
  const std::string sc = testing_util::SourcePath("bench/scenarios/paper/known_planar.yaml");
  const fs::path out = dir_ / "o";
  ASSERT_EQ(Vsplan("run " + sc + " --planner straight_line --out " + out.string()).code, 0);
  for (const char* name : {"plan.csv.tmp-mine", "summary.json.tmp-1", "plan.csv.vsplan-tmp-x1"}) {
    std::ofstream(out / name) << "mine\n";
    const Result r = Vsplan("run " + sc + " --out " + out.string());
    EXPECT_EQ(r.code, 2) << name << ": " << r.err;
    EXPECT_NE(r.err.find(name), std::string::npos) << r.err;
    EXPECT_EQ(Slurp(out / name), "mine\n") << name;
    EXPECT_NE(Slurp(out / "summary.json").find("straight_line"), std::string::npos);
    fs::remove(out / name);
  }
  // vsplan's own temporary (a killed run's) is recognised: the folder is replaced.
  std::ofstream(out / "plan.csv.vsplan-tmp-12345") << "partial";
  const Result r = Vsplan("run " + sc + " --out " + out.string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(out / "plan.csv.vsplan-tmp-12345"));
  EXPECT_NE(Slurp(out / "summary.json").find("potential_field"), std::string::npos);
}

// Issue 25, finding 2: generate --out replaces a previous output of generate only (its exact header), any other
// regular file with --force only, and never a symbolic link, a FIFO, a device or a folder.
TEST_F(Cli, GenerateReplacesOnlyItsOwnOutputAndNeverANonRegularFile) {
  const std::string gen = "generate random_displacement --seed 7 --index 3 --out ";
  const fs::path mine = dir_ / "mine.yaml";
  std::ofstream(mine) << "name: my own scenario\n";
  Result r = Vsplan(gen + mine.string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(mine.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  EXPECT_EQ(Slurp(mine), "name: my own scenario\n");
  r = Vsplan(gen + mine.string() + " --force");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(Slurp(mine).rfind("# Generated by: vsplan generate random_displacement --seed 7 --index 3", 0), 0u);
  // A previous output is replaced without --force.
  const fs::path prev = dir_ / "prev.yaml";
  ASSERT_EQ(Vsplan("generate random_displacement --seed 7 --index 1 --out " + prev.string()).code, 0);
  r = Vsplan(gen + prev.string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(Slurp(prev), Slurp(mine));
  // A symbolic link (to a file of the user's), a FIFO, a folder, a device: refused, even with --force.
  const fs::path target = dir_ / "target.yaml", link = dir_ / "link.yaml", fifo = dir_ / "fifo", folder = dir_ / "d";
  std::ofstream(target) << "mine\n";
  fs::create_symlink(target, link);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  fs::create_directories(folder);
  std::vector<std::pair<std::string, std::string>> cases = {
      {link.string(), "symbolic link"}, {fifo.string(), "FIFO"}, {folder.string(), "folder"}};
  // A device: a node of our own with /dev/null's numbers (as root), never /dev/null itself, so that a regression
  // run as root replaces the test's node, not the machine's (the old code turned /dev/null into a file).
  const fs::path device = dir_ / "null_device";
  const bool have_device = ::mknod(device.c_str(), S_IFCHR | 0666, ::makedev(1, 3)) == 0;
  if (have_device) cases.emplace_back(device.string(), "device");
  for (const auto& [path, what] : cases) {
    for (const char* force : {"", " --force"}) {
      r = Vsplan(gen + path + force);
      EXPECT_EQ(r.code, 2) << path << force << ": " << r.err;
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
      EXPECT_NE(r.err.find(path + ": is a " + what), std::string::npos) << r.err;
    }
  }
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(Slurp(target), "mine\n");
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_TRUE(fs::is_empty(folder));
  if (have_device) {
    EXPECT_TRUE(fs::is_character_file(device));
  }
  // An empty --out: one line, exit 2 (was `vsplan: : Invalid argument`, exit 3).
  r = Vsplan("generate random_displacement --index 0 --out ''");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--out: an empty file name"), std::string::npos) << r.err;
  for (const auto& e : fs::directory_iterator(dir_)) {
    EXPECT_EQ(e.path().filename().string().find("tmp"), std::string::npos) << "left behind: " << e.path();
  }
}

// Issue 25, finding 5: a failed write on standard output is exit 3 with one line, not exit 0.
TEST_F(Cli, AWriteErrorOnStandardOutputIsExit3) {
  if (!fs::is_character_file("/dev/full")) GTEST_SKIP() << "no /dev/full";
  const std::string sc = testing_util::SourcePath("bench/scenarios/paper/known_planar.yaml");
  for (const std::string& args : std::vector<std::string>{"list planners", "list planners --verbose", "--version",
                                                          "-q run " + sc + " --out " + (dir_ / "r").string()}) {
    const std::string cmd = std::string(VSPLAN_BINARY) + " " + args + " > /dev/full 2> " + (dir_ / "stderr").string();
    const int status = std::system(cmd.c_str());
    EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 3) << args;
    const std::string err = Slurp(dir_ / "stderr");
    EXPECT_EQ(err, "vsplan: standard output: write failed: No space left on device\n") << args;
  }
  EXPECT_TRUE(fs::exists(dir_ / "r" / "summary.json"));  // the run's files were written; its result line was not
  EXPECT_EQ(Vsplan("list planners").code, 0);
}

// Issue 25, finding 8: a file that cannot be written says why (here: the file size limit, EFBIG).
TEST_F(Cli, AFailedWriteNamesTheSystemsReason) {
  const std::string sc = testing_util::SourcePath("bench/scenarios/paper/known_planar.yaml");
  const fs::path out = dir_ / "r";
  const std::string cmd = "(trap '' XFSZ; ulimit -f 4; exec " + std::string(VSPLAN_BINARY) + " run " + sc +
                          " --out " + out.string() + ") > /dev/null 2> " + (dir_ / "stderr").string();
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 3);
  const std::string err = Slurp(dir_ / "stderr");
  EXPECT_NE(err.find(": write failed: File too large"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_FALSE(fs::exists(out));
}

// Issue 25, finding 6: `--plugin NAME` without a slash is the file NAME in the current folder, never a library
// of that name on the search path (`libm.so.6` used to load the system's libm).
TEST_F(Cli, PluginWithoutASlashIsTheFileInTheCurrentFolder) {
  const std::string cmd_head = "cd " + dir_.string() + " && " + VSPLAN_BINARY;
  const auto run = [&](const std::string& args) {
    const int status = std::system((cmd_head + " " + args + " > /dev/null 2> " + (dir_ / "stderr").string()).c_str());
    return Result{WIFEXITED(status) ? WEXITSTATUS(status) : -1, "", Slurp(dir_ / "stderr")};
  };
  Result r = run("--plugin libm.so.6 list planners");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("./libm.so.6: cannot load plugin"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("No such file"), std::string::npos) << r.err;
  // A file of that name in the current folder is the one loaded (here: not a library, so refused naming it).
  std::ofstream(dir_ / "p.so") << "not a library\n";
  r = run("--plugin p.so list planners");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("./p.so: cannot load plugin"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("No such file"), std::string::npos) << r.err;
}

// summary.json is valid JSON whatever bytes the scenario's name holds (invalid UTF-8, quotes, control characters).
TEST_F(Cli, SummaryJsonIsValidJsonForAnyName) {
  std::string text = Slurp(testing_util::SourcePath("bench/scenarios/paper/known_planar.yaml"));
  const size_t at = text.find("\nname:");
  ASSERT_NE(at, std::string::npos);
  const size_t eol = text.find('\n', at + 1);
  text.replace(at + 1, eol - at - 1, "name: \"bad \\xFF\\xFE utf8 \\\" and \\t tab\"");
  const fs::path p = dir_ / "named.yaml";
  std::ofstream(p, std::ios::binary) << text;
  const fs::path out = dir_ / "o";
  const Result r = Vsplan("run " + p.string() + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(Slurp(out / "summary.json"), nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << Slurp(out / "summary.json");
  EXPECT_NE(j["scenario"].get<std::string>().find("utf8 \" and \t tab"), std::string::npos);
}

TEST_F(Cli, VersionNamesTheRevisionAndTheLibraries) {
  const Result r = Vsplan("--version");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("vsplan 0.1.0 (", 0), 0u) << r.out;
  for (const char* lib : {"eigen 3.", "ompl 1.", "nlopt 2.", "ceres 2.", "opencv 4.", "yaml-cpp 0.", "compiler "}) {
    EXPECT_NE(r.out.find(lib), std::string::npos) << lib << " in\n" << r.out;
  }
}

TEST_F(Cli, SetBeforeOrAfterTheScenario) {
  const std::string sc = testing_util::SourcePath("bench/scenarios/paper/known_planar.yaml");
  const Result before = Vsplan("run --set planner.options.n_poses=300 " + sc + " --out " + (dir_ / "a").string());
  ASSERT_EQ(before.code, 0) << before.err;
  const Result after = Vsplan("run " + sc + " --set planner.options.n_poses=300 --out " + (dir_ / "b").string());
  ASSERT_EQ(after.code, 0) << after.err;
  EXPECT_NE(Slurp(dir_ / "a" / "summary.json").find("n_poses=300"), std::string::npos);
  EXPECT_EQ(Slurp(dir_ / "a" / "plan.csv"), Slurp(dir_ / "b" / "plan.csv"));
}

TEST_F(Cli, ListPlanners) {
  const Result r = Vsplan("list planners");
  EXPECT_EQ(r.code, 0);
  for (const char* n : {"potential_field\n", "straight_line\n", "ibvs_classic\n", "pbvs\n", "image_line\n"}) {
    EXPECT_NE(r.out.find(n), std::string::npos) << n;
  }
  // docs/cli.md names every registered planner.
  const std::string doc = Slurp(testing_util::SourcePath("docs/cli.md"));
  std::istringstream names(r.out);
  std::string name;
  while (std::getline(names, name)) EXPECT_NE(doc.find("`" + name + "`"), std::string::npos) << name << " in docs/cli.md";
}

// vsplan list families: every generated family, in the generator's order; --verbose gives each a summary and
// the parameters the generator accepts with their defaults; generate --help and docs/cli.md name them all.
TEST_F(Cli, ListFamilies) {
  const Result r = Vsplan("list families");
  ASSERT_EQ(r.code, 0) << r.err;
  std::string expected;
  for (const std::string& f : FamilyNames()) expected += f + "\n";
  EXPECT_EQ(r.out, expected);
  const Result v = Vsplan("list families --verbose");
  ASSERT_EQ(v.code, 0) << v.err;
  const Result help = Vsplan("generate --help");
  const std::string doc = Slurp(testing_util::SourcePath("docs/cli.md"));
  for (const std::string& f : FamilyNames()) {
    EXPECT_FALSE(FamilySummary(f).empty()) << f;
    std::string block = f + "\t" + FamilySummary(f) + "\tparameters:";
    for (const auto& kv : FamilyParameterDefaults(f)) block += "\n  " + kv.first + " = " + kv.second;
    EXPECT_NE(v.out.find(block + "\n"), std::string::npos) << f;
    EXPECT_NE(help.out.find(f), std::string::npos) << f << " in generate --help";
    EXPECT_NE(doc.find("`" + f + "`"), std::string::npos) << f << " in docs/cli.md";
  }
  EXPECT_TRUE(FamilySummary("no_such_family").empty());
  EXPECT_NE(Vsplan("list widgets").code, 0);
}

// --verbose says what each planner promises (its PlannerCapabilities), module planners included.
TEST_F(Cli, ListPlannersVerboseSaysWhatEachPromises) {
  const Result r = Vsplan("list planners --verbose");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto promises = [&r](const std::string& name) {
    const size_t at = r.out.find(name + "\t");
    const size_t line = r.out.find("\n  promises: ", at);
    return at == std::string::npos || line == std::string::npos ? std::string()
                                                              : r.out.substr(line + 13, r.out.find('\n', line + 1) - line - 13);
  };
  EXPECT_EQ(promises("ompl_rrtconnect"), "plans a path, keeps visibility, keeps joint limits, deterministic, unknown target");
  EXPECT_EQ(promises("ompl_rrtstar"), "plans a path, keeps visibility, keeps joint limits, unknown target");
  EXPECT_EQ(promises("nlopt_slsqp"), promises("ompl_rrtconnect"));
  for (const auto& name : BuiltinRegistry().Names()) EXPECT_FALSE(promises(name).empty()) << name;
}

// Issue 13: the OMPL and NLopt planners and the estimators are modules, loaded on first use (core/plugin.h).
// With VSPLAN_MODULE_DIR naming an empty folder no module can be found: what needs none works as before.
TEST_F(Cli, ListingAndAKnownTargetRunLoadNoModule) {
  const std::string none = "VSPLAN_MODULE_DIR=" + (dir_ / "no_modules").string();
  fs::create_directories(dir_ / "no_modules");
  const Result with = Vsplan("list planners --verbose");
  const Result without = Vsplan("list planners --verbose", none);
  EXPECT_EQ(without.code, 0) << without.err;
  EXPECT_EQ(without.out, with.out);  // every planner, its description and options, declared without its code
  for (const char* n : {"ompl_rrtconnect\t", "ompl_bitstar\t", "nlopt_slsqp\t", "nlopt_cobyla\t"}) {
    EXPECT_NE(without.out.find(n), std::string::npos) << n;
  }
  const Result run = Vsplan("run " + testing_util::SourcePath("bench/scenarios/paper/known_planar.yaml") +
                                " --out " + (dir_ / "out").string(),
                            none);
  EXPECT_EQ(run.code, 0) << run.err;
}

// A missing module: one line naming the file, exit 2, nothing written (not a crash).
TEST_F(Cli, AMissingModuleIsOneLineNamingTheFile) {
  const std::string none = "VSPLAN_MODULE_DIR=" + (dir_ / "no_modules").string();
  const fs::path ompl = Variant("ompl", "name: potential_field\n  options: {gamma: 1, chi: 1, alpha_px: 40, n_poses: 500}",
                                "name: ompl_rrtconnect");
  const fs::path nlopt = Variant("nlopt", "name: potential_field\n  options: {gamma: 1, chi: 1, alpha_px: 40, n_poses: 500}",
                                 "name: nlopt_slsqp");
  const fs::path unknown = testing_util::SourcePath("bench/scenarios/paper/unknown_planar_correct.yaml");
  for (const auto& [scenario, file] : {std::pair{ompl, "libvsplan_ompl.so"}, std::pair{nlopt, "libvsplan_nlopt.so"},
                                       std::pair{unknown, "libvsplan_estimators.so"}}) {
    const fs::path out = dir_ / "out";
    const Result r = Vsplan("run " + scenario.string() + " --out " + out.string(), none);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(scenario.string()), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(out));
    EXPECT_EQ(Vsplan("run " + scenario.string() + " --out " + out.string()).code, 0) << scenario;  // found normally
    fs::remove_all(out);
  }
}

TEST_F(Cli, RunWritesTheThreeFiles) {
  const fs::path out = dir_ / "ok";
  const Result r = Vsplan("run " + testing_util::SourcePath("bench/scenarios/paper/known_planar.yaml") + " --out " +
                          out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string summary = Slurp(out / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"success\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"max_tracking_error_px\": "), std::string::npos);
  const std::string traj = Slurp(out / "trajectory.csv");
  EXPECT_EQ(traj.rfind("t_s,u1_px,v1_px", 0), 0u);
  EXPECT_GT(std::count(traj.begin(), traj.end(), '\n'), 100);
  EXPECT_TRUE(fs::exists(out / "plan.csv"));
}

TEST_F(Cli, MissingKey) { ExpectBadInput(Variant("missing", "desired:", "desire_typo:"), "desired"); }

TEST_F(Cli, WrongType) { ExpectBadInput(Variant("type", "au: 800", "au: eight"), "camera.intrinsics.au"); }

TEST_F(Cli, NaN) { ExpectBadInput(Variant("nan", "[0.08, 0.03, 0.47]", "[0.08, .nan, 0.47]"), "desired"); }

TEST_F(Cli, UnknownPlanner) {
  ExpectBadInput(Variant("planner", "name: potential_field", "name: potential_feld"), "potential_feld");
}

TEST_F(Cli, UnknownPlannerFromTheCommandLine) {
  ExpectBadInput(testing_util::SourcePath("bench/scenarios/paper/known_planar.yaml"), "nope", "--planner nope");
}

TEST_F(Cli, TargetBehindTheCamera) {
  ExpectBadInput(Variant("behind", "[0.08, 0.03, 0.47]", "[0.08, 0.03, -0.47]"), "behind");
}

TEST_F(Cli, MalformedYaml) { ExpectBadInput(Variant("malformed", "", "camera: [unclosed"), "invalid YAML"); }

// The planner refuses the problem (invalid_input): exit 2, one line naming the scenario, nothing written (it
// was exit 0 with a summary.json saying invalid_input). fig10's 40 % wrong estimated camera predicts a point of
// the initial image outside it; u0 = -1e6 puts every point outside.
TEST_F(Cli, PlannerRefusalIsBadInputAndWritesNothing) {
  const std::string fig10 = testing_util::SourcePath("bench/scenarios/paper/fig10.yaml");
  // With the file's poses the estimated camera (40 % error) predicts the initial image outside the image
  // (planner.poses: auto estimates them from the images instead, and the plan succeeds).
  ExpectBadInput(fig10, "refuses the problem (invalid_input): a target point is outside the initial image",
                 "--planner potential_field --set planner.poses=given -qq");  // -qq: the warning about given poses
  ExpectBadInput(fig10, "invalid_input", "--planner potential_field --set camera.intrinsics.u0=-1e6");
}

TEST_F(Cli, BadOverride) {
  ExpectBadInput(testing_util::SourcePath("bench/scenarios/paper/known_planar.yaml"), "control.gain",
                 "--set control.gain=-1");
}

// The reproducers of issue 10: each is one line naming the key and the value, exit 2, nothing written.
TEST_F(Cli, StepCountsAndRangesAreCheckedAtLoad) {
  const fs::path kp = testing_util::SourcePath("bench/scenarios/paper/known_planar.yaml");
  ExpectBadInput(kp, "stop.extra_time_s: must be <= 1e+06 s, got 1e+10", "--set stop.extra_time_s=1e10");
  ExpectBadInput(kp, "stop.max_time_s: must be <= 1e+06 s, got 1e+10", "--set stop.max_time_s=1e10");
  ExpectBadInput(kp, "at control.period_s = 1e-300 s", "--set control.period_s=1e-300");
  ExpectBadInput(kp, "more than the 200000 of one run", "--planner ibvs_classic --set control.period_s=1e-7");
  ExpectBadInput(kp, "option 'n_poses' must be <= 100000 (poses per plan), got 1000000000",
                 "--set planner.options.n_poses=1000000000");
  ExpectBadInput(kp, "disturbances.frame_period_s: must be <= 1e+06 s, got 1e+300",
                 "--set disturbances.frame_period_s=1e300");
  ExpectBadInput(kp, "camera.intrinsics.au: '1e-320' is too small", "--set camera.intrinsics.au=1e-320");
  ExpectBadInput(kp, "control.period_s: must be <= 1e+06 s, got 1e+308", "--set control.period_s=1e308");
  ExpectBadInput(kp, "camera.width_px: expected an integer, got '0x280'", "--set camera.width_px=0x280");
  ExpectBadInput(kp, "target.plane_points: element 1: expected a point number (an integer from 1 to 32), got 1e+300",
                 "--set target.known=false --set target.plane_points=[1e300,2,3]");
  ExpectBadInput(kp, "disturbances.velocity_limits.joint: needs a robot", "--set disturbances.velocity_limits.joint=1");
  ExpectBadInput(kp, "target.size_m: the target is degenerate", "--set target.size_m=1e-12");
}

// --planner swaps the planner: a --set option it lacks is an error; the file's own options it lacks are
// reported (a warning line, and summary.unused_keys).
TEST_F(Cli, PlannerSwapRefusesSetOptionsAndReportsFileOptions) {
  const fs::path kp = testing_util::SourcePath("bench/scenarios/paper/known_planar.yaml");
  ExpectBadInput(kp, "--set planner.options.gama: planner 'straight_line' has no option 'gama'",
                 "--planner straight_line --set planner.options.gama=2");
  ExpectBadInput(kp, "planner 'potential_field' has no option 'gama'", "--set planner.options.gama=2");
  const fs::path out = dir_ / "pbvs";
  const Result r = Vsplan("run " + kp.string() + " --planner pbvs --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* k : {"alpha_px", "chi", "gamma", "n_poses"}) {
    EXPECT_NE(r.err.find("vsplan: warning: " + kp.string() + ": planner.options." + k + ": not used by planner 'pbvs'"),
              std::string::npos)
        << r.err;
  }
  // The four warnings and the progress line (info) that names the output folder.
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 5) << r.err;
  EXPECT_NE(r.err.find("vsplan: run: wrote " + out.string()), std::string::npos) << r.err;
  // The shared keys carry over without a word.
  const Result same = Vsplan("run " + kp.string() + " --planner image_line --set planner.options.n_poses=300 --out " +
                             (dir_ / "line").string());
  ASSERT_EQ(same.code, 0) << same.err;
  EXPECT_EQ(same.err.find("planner.options.n_poses"), std::string::npos) << same.err;
}

// A name with a newline or a control character still prints one line.
// Issue 25, finding 4: `vsplan run` refuses oversized input like any bad input (one line, exit 2, nothing
// written): a file over 1 MiB before it is read, nesting deeper than 64 and a scalar over 64 KiB before parsing.
TEST_F(Cli, OversizedInputIsRefusedBeforeParsing) {
  std::string text = Slurp(testing_util::SourcePath("bench/scenarios/paper/known_planar.yaml"));
  const fs::path big = dir_ / "big.yaml";
  std::ofstream(big) << text << std::string(1048577 - text.size(), '\n');
  ExpectBadInput(big, "the file is 1048577 bytes, more than the 1 MiB (1048576 bytes) allowed for a scenario file "
                      "(VSPLAN_MAX_INPUT_MB=N raises it to N MiB)");
  const Result raised = Vsplan("run " + big.string() + " --planner ibvs_classic --out " + (dir_ / "raised").string(),
                               "VSPLAN_MAX_INPUT_MB=2");
  EXPECT_EQ(raised.code, 0) << raised.err;
  ExpectBadInput(Variant("deep", "", "foo: " + std::string(100000, '[')),
                 "nesting deeper than 64 levels of lists and maps");
  ExpectBadInput(Variant("long", "", "description2: " + std::string(100000, 'x')),
                 "description2: a value of 100000 bytes ('xxxxxxxxxxxxxxxxxxxx...'), more than the 65536 bytes (64 KiB)");
  const Result bad_env = Vsplan("run " + big.string() + " --out " + (dir_ / "o").string(), "VSPLAN_MAX_INPUT_MB=lots");
  EXPECT_EQ(bad_env.code, 2);
  EXPECT_NE(bad_env.err.find("VSPLAN_MAX_INPUT_MB (the size cap of an input file, MiB): "), std::string::npos)
      << bad_env.err;
  EXPECT_FALSE(fs::exists(dir_ / "o"));
}

// Issue 25, finding 8: a metric that does not apply prints as n/a with the reason (null in summary.json), not nan.
TEST_F(Cli, RunLineSaysNotApplicableWhereSummaryHasNull) {
  const fs::path out = dir_ / "ibvs";
  const Result r = Vsplan("run " + testing_util::SourcePath("bench/scenarios/paper/known_planar.yaml") +
                          " --planner ibvs_classic --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(", 0 poses, planned margin n/a (the plan has no images), tracked margin "), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find(" px, max tracking error n/a (the law follows no reference), final error "), std::string::npos)
      << r.out;
  const nlohmann::json j = nlohmann::json::parse(Slurp(out / "summary.json"));
  EXPECT_TRUE(j["planned_min_margin_px"].is_null());
  EXPECT_TRUE(j["max_tracking_error_px"].is_null());
  EXPECT_TRUE(j["tracked_min_margin_px"].is_number());
}

// Issue 25, finding 9: a unit slip is a warning on stderr, and the run goes on and exits as before.
TEST_F(Cli, AUnitSlipIsAWarningAndTheRunGoesOn) {
  const std::string kp = testing_util::SourcePath("bench/scenarios/paper/known_planar.yaml");
  const fs::path out = dir_ / "slip";
  const Result r = Vsplan("run " + kp + " --planner ibvs_classic --set control.period_s=40 --out " + out.string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("vsplan: warning: " + kp + ": control.period_s: 40 s is outside the plausible range [0.0001, 1] "
                       "s of a control period (milliseconds written as seconds?)\n"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("vsplan: warning: " + kp + ": control.gain x control.period_s = 5 x 40 s = 200, above 1"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  const Result radians = Vsplan("run " + kp + " --planner ibvs_classic --set initial.theta_u_deg=[0,0,2.8] --out " +
                                (dir_ / "rad").string());
  EXPECT_EQ(radians.code, 0) << radians.err;
  EXPECT_NE(radians.err.find("initial.theta_u_deg: [0, 0, 2.8] is a rotation of 2.8 deg; read as radians it would be "
                             "160.4 deg"),
            std::string::npos)
      << radians.err;
  const Result fine = Vsplan("run " + kp + " --planner ibvs_classic --out " + (dir_ / "fine").string());
  EXPECT_EQ(fine.code, 0) << fine.err;
  EXPECT_EQ(fine.err.find("plausible"), std::string::npos) << fine.err;
  EXPECT_EQ(fine.err.find("radians"), std::string::npos) << fine.err;
}

TEST_F(Cli, RunLineIsOneLine) {
  const fs::path out = dir_ / "named";
  const Result r = Vsplan("run " + testing_util::SourcePath("bench/scenarios/paper/known_planar.yaml") +
                          " --set 'name=\"a\\nb\\x01c\"' --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_EQ(r.out.rfind("a\\nb\\x01c potential_field: ", 0), 0u) << r.out;
}

// ---- Logging (core/log.h; docs/cli.md, "Logging"): levels filter, progress on stderr, results on stdout ----

TEST(Log, LevelsFilterAndOneLinePerMessage) {
  std::ostringstream os;
  {
    const LogSinkScope scope(&os, LogLevel::kWarn);
    LogDebug("not shown");
    LogInfo("not shown either");
    LogWarn("two\nlines");
    Log(LogLevel::kError, "bad");
    EXPECT_TRUE(LogEnabled(LogLevel::kWarn));
    EXPECT_FALSE(LogEnabled(LogLevel::kInfo));
  }
  EXPECT_EQ(os.str(), "vsplan: warning: two lines\nvsplan: error: bad\n");
  LogWarn("after the scope: nowhere");
  EXPECT_EQ(CurrentLogLevel(), LogLevel::kOff);
  EXPECT_EQ(os.str(), "vsplan: warning: two lines\nvsplan: error: bad\n");
  LogLevel l = LogLevel::kInfo;
  for (const char* t : {"trace", "debug", "info", "warn", "error", "off"}) {
    ASSERT_TRUE(LogLevelFromString(t, &l)) << t;
    EXPECT_STREQ(ToString(l), t);
  }
  EXPECT_FALSE(LogLevelFromString("warning", &l));
}

TEST_F(Cli, ProgressOnStderrResultsOnStdoutAndQuietPrintsNoProgress) {
  const std::string sc = testing_util::SourcePath("bench/scenarios/paper/known_planar.yaml");
  const Result def = Vsplan("run " + sc + " --out " + (dir_ / "a").string());
  ASSERT_EQ(def.code, 0) << def.err;
  EXPECT_EQ(std::count(def.out.begin(), def.out.end(), '\n'), 1) << def.out;  // the result line only
  EXPECT_EQ(def.out.rfind("known_planar potential_field: success (", 0), 0u) << def.out;
  EXPECT_NE(def.err.find("vsplan: run: wrote " + (dir_ / "a").string()), std::string::npos) << def.err;
  EXPECT_EQ(def.err.find("debug:"), std::string::npos) << def.err;

  const Result quiet = Vsplan("-q run " + sc + " --out " + (dir_ / "b").string());
  ASSERT_EQ(quiet.code, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");
  EXPECT_EQ(quiet.out, def.out);

  const Result verbose = Vsplan("run " + sc + " --out " + (dir_ / "c").string() + " -v");  // after the subcommand too
  ASSERT_EQ(verbose.code, 0) << verbose.err;
  EXPECT_NE(verbose.err.find("vsplan: debug: run: "), std::string::npos) << verbose.err;
  EXPECT_EQ(verbose.out, def.out);

  const Result off = Vsplan("run " + sc + " --out " + (dir_ / "d").string() + " --log-level off");
  ASSERT_EQ(off.code, 0) << off.err;
  EXPECT_EQ(off.err, "");
}

TEST_F(Cli, WarningsStayUnderQuietAndGoUnderLogLevelError) {
  const std::string sc = testing_util::SourcePath("bench/scenarios/paper/known_planar.yaml");
  const Result q = Vsplan("run " + sc + " --planner pbvs -q --out " + (dir_ / "a").string());
  ASSERT_EQ(q.code, 0) << q.err;
  EXPECT_NE(q.err.find("vsplan: warning: "), std::string::npos) << q.err;
  EXPECT_EQ(q.err.find("vsplan: run: wrote"), std::string::npos) << q.err;
  const Result e = Vsplan("run " + sc + " --planner pbvs --log-level error --out " + (dir_ / "b").string());
  ASSERT_EQ(e.code, 0) << e.err;
  EXPECT_EQ(e.err, "");
}

TEST_F(Cli, OmplMessagesAreRoutedIntoTheLogAtDebug) {
  const std::string sc = testing_util::SourcePath("bench/scenarios/paper/known_planar.yaml");
  const std::string set = " --planner ompl_rrtconnect ";
  const Result def = Vsplan("run " + sc + set + "--out " + (dir_ / "a").string());
  ASSERT_EQ(def.code, 0) << def.err;
  EXPECT_EQ(def.err.find("ompl:"), std::string::npos) << def.err;  // OMPL's info is vsplan's debug
  const Result v = Vsplan("run " + sc + set + "-v --out " + (dir_ / "b").string());
  ASSERT_EQ(v.code, 0) << v.err;
  EXPECT_NE(v.err.find("vsplan: debug: ompl: RRTConnect: "), std::string::npos) << v.err;
  EXPECT_EQ(v.out, def.out);  // stdout is the result whatever the level
}

TEST_F(Cli, BadLogLevelIsOneLineExit2) {
  const std::string sc = testing_util::SourcePath("bench/scenarios/paper/known_planar.yaml");
  Result r = Vsplan("run " + sc + " --log-level loud --out " + (dir_ / "a").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "vsplan: --log-level: 'loud' is not a level (trace, debug, info, warn, error, off)\n");
  r = Vsplan("-q -v run " + sc + " --out " + (dir_ / "a").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "a"));
}

TEST_F(Cli, BenchProgressIsInfo) {
  const fs::path suite = dir_ / "one.yaml";
  std::ofstream(suite) << "name: one\nscenarios:\n  - file: "
                       << testing_util::SourcePath("bench/scenarios/paper/known_planar.yaml")
                       << "\nplanners:\n  - name: straight_line\n";
  const Result def = Vsplan("bench " + suite.string() + " --jobs 1 --out " + (dir_ / "a").string());
  ASSERT_EQ(def.code, 0) << def.err;
  EXPECT_NE(def.err.find("bench: 1/1 done"), std::string::npos) << def.err;
  EXPECT_EQ(def.out.rfind("bench one: 1/1 cases in runs.csv", 0), 0u) << def.out;
  const Result quiet = Vsplan("bench " + suite.string() + " -q --jobs 1 --out " + (dir_ / "b").string());
  ASSERT_EQ(quiet.code, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");
}

// ---- --help (docs/cli.md): every subcommand has an example and its exit codes ----

TEST_F(Cli, HelpOfEverySubcommandHasAnExampleAndTheExitCodes) {
  for (const std::string sub : {"", "list", "run", "bench", "bench merge", "generate", "conformance"}) {
    SCOPED_TRACE(sub);
    const Result r = Vsplan(sub + " --help");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    const std::string example = "Example:\n  vsplan " + (sub.empty() ? std::string("run") : sub) + " ";
    EXPECT_NE(r.out.find(example), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("Exit status:\n  0  done"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("  2  bad input"), std::string::npos) << r.out;
    if (sub != "list" && sub != "conformance") {
      EXPECT_NE(r.out.find("  3  an output could not be written"), std::string::npos) << r.out;
    }
    if (!sub.empty()) {
      EXPECT_NE(r.out.find("Usage: " + sub.substr(sub.rfind(' ') + 1)), std::string::npos) << r.out;
    }
  }
}

// The examples of `run --help` and `generate --help` run as printed (from the source folder).
TEST_F(Cli, HelpExamplesRun) {
  for (const std::string sub : {"run", "generate"}) {
    const Result h = Vsplan(sub + " --help");
    const size_t at = h.out.find("Example:\n  vsplan ");
    ASSERT_NE(at, std::string::npos) << h.out;
    const size_t from = at + std::string("Example:\n  vsplan ").size();
    std::string args = h.out.substr(from, h.out.find('\n', from) - from);
    for (const char* out : {"out/kp", "case3.yaml"}) {
      const size_t k = args.find(out);
      if (k != std::string::npos) args.replace(k, std::string(out).size(), (dir_ / out).string());
    }
    const size_t b = args.find(" bench/");
    if (b != std::string::npos) args.insert(b + 1, std::string(VSPLAN_SOURCE_DIR) + "/");
    const Result r = Vsplan("-q " + args);
    EXPECT_EQ(r.code, 0) << args << "\n" << r.err;
  }
}

// `vsplan conformance`: one line per check on stdout, exit 0 when none failed, 2 for an unknown planner.
TEST_F(Cli, ConformanceOnePlannerOneLinePerCheck) {
  const Result r = Vsplan("conformance --planner straight_line");
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 5) << r.out;
  EXPECT_EQ(r.out.rfind("PASS straight_line SolvesThePaperScenariosItPromisesToAndNeverReturnsNaN\n", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("\nSKIP straight_line InfeasibleProblemIsAnHonestFailure: promises no visibility\n"),
            std::string::npos) << r.out;
  const Result bad = Vsplan("conformance --planner nope");
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(bad.err, "vsplan: conformance: --planner nope: no such planner (vsplan list planners)\n");
  EXPECT_EQ(bad.out, "");
}

}  // namespace
}  // namespace vsplan
