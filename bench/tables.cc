#include "bench/tables.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "bench/suite.h"
#include "bench/writers.h"
#include "core/metrics.h"
#include "core/status.h"

#if __has_include(<CLI/Version.hpp>)
#include <CLI/Version.hpp>
#endif
#if __has_include(<ceres/version.h>)
#include <ceres/version.h>
#endif
#if __has_include(<ompl-1.5/ompl/config.h>)
#include <ompl-1.5/ompl/config.h>
#endif
#if __has_include(<yaml-cpp/dll.h>)
#define VSPLAN_HAVE_YAML_CPP_HEADERS 1
#endif

namespace vsplan {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------------------
// CSV, atomic files

std::string CsvCell(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) {
    if (c == '"') o += '"';
    o += c;
  }
  return o + "\"";
}

bool CsvSplit(const std::string& line, std::vector<std::string>* cells) {
  cells->clear();
  std::string cur;
  bool quoted = false, was_quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          cur += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        cur += c;
      }
    } else if (c == '"' && cur.empty() && !was_quoted) {
      quoted = was_quoted = true;
    } else if (c == ',') {
      cells->push_back(cur);
      cur.clear();
      was_quoted = false;
    } else {
      cur += c;
    }
  }
  if (quoted) return false;
  cells->push_back(cur);
  return true;
}

std::vector<std::string> RunsHeader() {
  std::vector<std::string> h = {"case_id", "suite", "scenario", "planner", "options", "variant", "seed"};
  for (const auto& kv : RunSummary().Columns()) h.push_back(kv.first);
  h.push_back("message");
  return h;
}

bool IsTimingColumn(const std::string& name) {
  return name == "plan_time_ms" || name == "sim_time_ms" || name.find("wall") != std::string::npos;
}

AtomicFile::AtomicFile(const std::string& path) : path_(path), tmp_(path + ".tmp-" + std::to_string(::getpid())) {
  f_ = std::fopen(tmp_.c_str(), "wb");
}

AtomicFile::~AtomicFile() {
  if (f_ != nullptr) {
    std::fclose(f_);
    std::remove(tmp_.c_str());
  }
}

void AtomicFile::Write(const std::string& s) {
  if (f_ != nullptr && !s.empty() && std::fwrite(s.data(), 1, s.size(), f_) != s.size()) failed_ = true;
}

void SyncFolder(const std::string& dir) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

bool AtomicFile::Commit(std::string* error) {
  if (f_ == nullptr) {
    *error = path_ + ": cannot open '" + tmp_ + "' for writing: " + std::strerror(errno);
    return false;
  }
  bool ok = !failed_ && std::fflush(f_) == 0 && ::fsync(::fileno(f_)) == 0;
  ok = std::fclose(f_) == 0 && ok;
  f_ = nullptr;
  if (!ok || std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    *error = path_ + ": write failed: " + std::strerror(errno);
    std::remove(tmp_.c_str());
    return false;
  }
  SyncFolder(fs::path(path_).parent_path().string());
  return true;
}

bool WriteFileAtomically(const std::string& path, const std::string& text, std::string* error) {
  AtomicFile f(path);
  f.Write(text);
  return f.Commit(error);
}

bool ManifestValue(const std::string& manifest_text, const std::string& key, std::string* json) {
  // ordered: a value read back and written again keeps its members' order.
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(manifest_text, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || !j.contains(key)) return false;
  *json = j[key].dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
  return true;
}

std::string JsonUnquote(const std::string& json) {
  const nlohmann::json j = nlohmann::json::parse(json, nullptr, /*allow_exceptions=*/false);
  if (j.is_string()) return j.get<std::string>();
  return json;
}

// ---------------------------------------------------------------------------------------------------------
// The derived files

namespace {

std::string Num(double v, const char* fmt = "%.10g") {
  if (!std::isfinite(v)) return "";
  char buf[40];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

bool ParseCell(const std::string& s, double* v) {
  if (s.empty()) return false;
  char* e = nullptr;
  *v = std::strtod(s.c_str(), &e);
  return *e == '\0' && std::isfinite(*v);
}

// Margins are better when larger: their worst is the minimum. Everything else (errors, times, lengths,
// rotations, straightness, counts) is worse when larger.
bool LargerIsBetter(const std::string& metric) { return metric.find("margin") != std::string::npos; }

// Linear interpolation between order statistics (R's type 7) of sorted values.
double Quantile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return NAN;
  const double h = (static_cast<double>(sorted.size()) - 1.0) * p;
  const size_t lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

struct Stat {
  long n = 0;
  double median = NAN, p90 = NAN, worst = NAN;
};

struct Group {
  std::string planner, options, variant;
  long runs = 0, success = 0, plan_success = 0;
  std::vector<Stat> stats;  // one per metric column
};

// Reads runs.csv line by line.
class RunsReader {
 public:
  explicit RunsReader(const std::string& path) : in_(path, std::ios::binary) {}
  bool ok() const { return static_cast<bool>(in_); }
  bool Header(std::vector<std::string>* cells) {
    std::string line;
    return static_cast<bool>(std::getline(in_, line)) && CsvSplit(line, cells);
  }
  // Next row; false at the end. *bad is set for a row that does not parse or has the wrong width.
  bool Next(size_t width, std::vector<std::string>* cells, bool* bad) {
    std::string line;
    if (!std::getline(in_, line)) return false;
    *bad = !CsvSplit(line, cells) || cells->size() != width;
    return true;
  }

 private:
  std::ifstream in_;
};

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

std::string ReadCommand(const std::string& cmd) {
  std::string out;
  if (FILE* p = ::popen(cmd.c_str(), "r")) {
    char buf[256];
    while (std::fgets(buf, sizeof buf, p) != nullptr) out += buf;
    ::pclose(p);
  }
  return Trim(out);
}

std::string ShellQuote(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

std::string GitRevision() {
  const fs::path self = fs::path(__FILE__);
  if (!self.is_absolute()) return "unknown";
  const std::string src = self.parent_path().parent_path().string();
  const std::string rev = ReadCommand("git -C " + ShellQuote(src) + " rev-parse HEAD 2>/dev/null");
  const bool hex = rev.size() >= 7 && std::all_of(rev.begin(), rev.end(), [](char c) { return std::isxdigit(c); });
  return hex ? rev : "unknown";
}

std::string BuildFlags() {
  std::string s;
#ifdef __OPTIMIZE__
  s += "optimised";
#else
  s += "not optimised";
#endif
#ifdef NDEBUG
  s += ", NDEBUG";
#else
  s += ", assertions on";
#endif
  return s;
}

// CMAKE_BUILD_TYPE from the CMakeCache.txt beside the running executable (the build folder), else from the
// compiler flags.
std::string BuildType() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    std::ifstream cache(exe.parent_path() / "CMakeCache.txt");
    std::string line;
    while (std::getline(cache, line)) {
      if (line.rfind("CMAKE_BUILD_TYPE:", 0) == 0) {
        const auto eq = line.find('=');
        if (eq != std::string::npos && eq + 1 < line.size()) return line.substr(eq + 1);
      }
    }
  }
#if defined(__OPTIMIZE__) && defined(NDEBUG)
  return "Release (from the flags)";
#elif !defined(__OPTIMIZE__) && !defined(NDEBUG)
  return "Debug (from the flags)";
#else
  return "unknown";
#endif
}

std::string CpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto c = line.find(':');
      if (c != std::string::npos) return Trim(line.substr(c + 1));
    }
  }
  return "unknown";
}

std::string Hostname() {
  char buf[256] = {0};
  if (::gethostname(buf, sizeof buf - 1) != 0 || buf[0] == '\0') return "unknown";
  return buf;
}

std::string Libraries() {
  std::ostringstream os;
  os << "{\"eigen\": \"" << EIGEN_WORLD_VERSION << "." << EIGEN_MAJOR_VERSION << "." << EIGEN_MINOR_VERSION << "\"";
#ifdef CLI11_VERSION
  os << ", \"cli11\": \"" << CLI11_VERSION << "\"";
#else
  os << ", \"cli11\": \"unknown\"";
#endif
  os << ", \"yaml-cpp\": \"unknown\"";
#ifdef OMPL_MAJOR_VERSION
  os << ", \"ompl\": \"" << OMPL_MAJOR_VERSION << "." << OMPL_MINOR_VERSION << "." << OMPL_PATCH_VERSION << "\"";
#else
  os << ", \"ompl\": \"unknown\"";
#endif
#ifdef CERES_VERSION_STRING
  os << ", \"ceres\": \"" << CERES_VERSION_STRING << "\"";
#else
  os << ", \"ceres\": \"unknown\"";
#endif
  os << ", \"nlopt\": \"unknown\", \"opencv\": \"unknown\"}";
  return os.str();
}

std::string Utc(std::time_t t, const char* fmt) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, fmt, &tm);
  return buf;
}

std::string TexEscape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '_': o += "\\_"; break;
      case '%': o += "\\%"; break;
      case '&': o += "\\&"; break;
      case '#': o += "\\#"; break;
      case '$': o += "\\$"; break;
      case '{': o += "\\{"; break;
      case '}': o += "\\}"; break;
      case '~': o += "\\textasciitilde{}"; break;
      case '^': o += "\\textasciicircum{}"; break;
      case '\\': o += "\\textbackslash{}"; break;
      default: o += c;
    }
  }
  return o;
}

std::string MdEscape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '|') o += '\\';
    o += c;
  }
  return o;
}

std::string GroupName(const Group& g) {
  return g.planner + (g.options.empty() ? "" : "[" + g.options + "]") + "/" + g.variant;
}

int StatusCode(const std::string& name) {
  Status s;
  return FromString(name, &s) ? static_cast<int>(s) : -1;
}

}  // namespace

bool WriteDerivedFiles(const std::string& dir, const ManifestInfo& info, std::string* error) {
  const std::string runs_path = dir + "/runs.csv";
  std::vector<std::string> header;
  {
    RunsReader r(runs_path);
    if (!r.ok() || !r.Header(&header)) {
      *error = runs_path + ": cannot read";
      return false;
    }
  }
  auto col = [&](const std::string& name) -> int {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  const int c_planner = col("planner"), c_options = col("options"), c_variant = col("variant"), c_seed = col("seed"),
            c_status = col("status"), c_plan_status = col("plan_status"), c_id = col("case_id"),
            c_plan_time = col("plan_time_ms"), c_sim_time = col("sim_time_ms");
  if (c_planner < 0 || c_options < 0 || c_variant < 0 || c_status < 0 || c_plan_status < 0 || c_id < 0) {
    *error = runs_path + ": unexpected header";
    return false;
  }
  // The metric columns: after the fixed ones, the numeric ones (not status, plan_status, message).
  std::vector<int> metrics;
  for (int i = kRunsFixedColumns; i < static_cast<int>(header.size()); ++i) {
    if (header[i] != "status" && header[i] != "plan_status" && header[i] != "message") metrics.push_back(i);
  }

  // Pass 1: the groups, in order of first appearance (= suite order), and the totals for ompl.log.
  std::vector<Group> groups;
  std::map<std::string, size_t> index;
  std::vector<std::string> cells;
  double total_time_s = 0.0;
  long rows = 0;
  {
    RunsReader r(runs_path);
    std::vector<std::string> h;
    r.Header(&h);
    bool bad = false;
    while (r.Next(header.size(), &cells, &bad)) {
      if (bad) {
        *error = runs_path + ": row " + std::to_string(rows + 1) + " does not have " + std::to_string(header.size()) +
                 " cells";
        return false;
      }
      ++rows;
      const std::string key = cells[c_planner] + '\n' + cells[c_options] + '\n' + cells[c_variant];
      auto it = index.find(key);
      if (it == index.end()) {
        it = index.emplace(key, groups.size()).first;
        Group g;
        g.planner = cells[c_planner];
        g.options = cells[c_options];
        g.variant = cells[c_variant];
        groups.push_back(g);
      }
      ++groups[it->second].runs;
      double t = 0.0;
      if (c_plan_time >= 0 && ParseCell(cells[c_plan_time], &t)) total_time_s += t / 1000.0;
      if (c_sim_time >= 0 && ParseCell(cells[c_sim_time], &t)) total_time_s += t / 1000.0;
    }
  }

  // ompl.log: OMPL's benchmark log format (ompl/tools/benchmark/Benchmark.cpp, saveResultsToStream), read by
  // ompl_benchmark_statistics.py. One "planner" per group.
  AtomicFile ompl(dir + "/ompl.log");
  {
    long max_runs = 0;
    for (const auto& g : groups) max_runs = std::max(max_runs, g.runs);
    std::ostringstream os;
    os << "vsplan version 0.1.0\n";
    os << "Experiment " << (info.suite_name.empty() ? "NO_NAME" : info.suite_name) << "\n";
    os << "0 experiment properties\n";
    os << "Running on " << Hostname() << "\n";
    os << "Starting at " << Utc(info.started, "%Y-%b-%d %H:%M:%S") << "\n";
    os << "<<<|\n" << info.suite_text << (info.suite_text.empty() || info.suite_text.back() == '\n' ? "" : "\n")
       << "|>>>\n";
    os << "<<<|\n" << CpuModel() << "\n|>>>\n";
    os << info.ompl_seed << " is the random seed\n";
    os << info.plan_time_limit_s << " seconds per run\n";
    os << "0 MB per run\n";
    os << max_runs << " runs per planner\n";
    os << Num(total_time_s) << " seconds spent to collect the data\n";
    os << "1 enum type\nstatus";
    for (int s = 0; s <= static_cast<int>(Status::kInvalidInput); ++s) os << '|' << ToString(static_cast<Status>(s));
    os << "\n" << groups.size() << " planners\n";
    ompl.Write(os.str());
  }
  auto ompl_group_header = [&](const Group& g) {
    std::ostringstream os;
    os << GroupName(g) << "\n0 common properties\n" << (6 + metrics.size()) << " properties for each run\n";
    os << "time REAL\nsolved BOOLEAN\nstatus ENUM\nsuccess BOOLEAN\ncase_index INTEGER\nseed INTEGER\n";
    for (int m : metrics) {
      const bool integer = header[m] == "n_poses" || header[m] == "iterations";
      os << header[m] << (integer ? " INTEGER\n" : " REAL\n");
    }
    os << g.runs << " runs\n";
    ompl.Write(os.str());
  };

  // Pass per group: the statistics of each metric over the group's runs where it is defined, and the
  // group's runs in ompl.log.
  for (Group& g : groups) {
    ompl_group_header(g);
    std::vector<std::vector<double>> values(metrics.size());
    RunsReader r(runs_path);
    std::vector<std::string> h;
    r.Header(&h);
    bool bad = false;
    while (r.Next(header.size(), &cells, &bad)) {
      if (cells[c_planner] != g.planner || cells[c_options] != g.options || cells[c_variant] != g.variant) continue;
      const bool success = cells[c_status] == "success", solved = cells[c_plan_status] == "success";
      g.success += success;
      g.plan_success += solved;
      std::ostringstream os;
      double plan_ms = 0.0;
      os << (c_plan_time >= 0 && ParseCell(cells[c_plan_time], &plan_ms) ? Num(plan_ms / 1000.0) : "") << "; "
         << (solved ? 1 : 0) << "; " << StatusCode(cells[c_status]) << "; " << (success ? 1 : 0) << "; "
         << CaseIndexFromId(cells[c_id]) << "; " << (c_seed >= 0 ? cells[c_seed] : "") << "; ";
      for (size_t k = 0; k < metrics.size(); ++k) {
        double v = 0.0;
        if (ParseCell(cells[metrics[k]], &v)) values[k].push_back(v);
        os << cells[metrics[k]] << "; ";
      }
      os << "\n";
      ompl.Write(os.str());
    }
    ompl.Write(".\n");
    g.stats.resize(metrics.size());
    for (size_t k = 0; k < metrics.size(); ++k) {
      std::vector<double>& v = values[k];
      std::sort(v.begin(), v.end());
      Stat& s = g.stats[k];
      s.n = static_cast<long>(v.size());
      if (v.empty()) continue;
      const bool larger_better = LargerIsBetter(header[metrics[k]]);
      s.median = Quantile(v, 0.5);
      s.p90 = Quantile(v, larger_better ? 0.1 : 0.9);
      s.worst = larger_better ? v.front() : v.back();
    }
  }
  if (!ompl.Commit(error)) return false;

  // summary.csv
  {
    std::ostringstream os;
    os << "planner,options,variant,runs,success_rate,plan_success_rate";
    for (int m : metrics) {
      os << ',' << header[m] << "_n," << header[m] << "_median," << header[m] << "_p90," << header[m] << "_worst";
    }
    os << '\n';
    for (const Group& g : groups) {
      os << CsvCell(g.planner) << ',' << CsvCell(g.options) << ',' << CsvCell(g.variant) << ',' << g.runs << ','
         << Num(static_cast<double>(g.success) / g.runs) << ',' << Num(static_cast<double>(g.plan_success) / g.runs);
      for (const Stat& s : g.stats) os << ',' << s.n << ',' << Num(s.median) << ',' << Num(s.p90) << ',' << Num(s.worst);
      os << '\n';
    }
    if (!WriteFileAtomically(dir + "/summary.csv", os.str(), error)) return false;
  }

  // table.md and table.tex: the main metrics.
  auto stat = [&](const Group& g, const std::string& name) -> const Stat* {
    for (size_t k = 0; k < metrics.size(); ++k) {
      if (header[metrics[k]] == name) return &g.stats[k];
    }
    return nullptr;
  };
  struct Cell {
    const char* metric;
    int which;  // 0 median, 1 p90, 2 worst
  };
  const Cell cells_main[] = {{"max_tracking_error_px", 0}, {"max_tracking_error_px", 1}, {"planned_min_margin_px", 2},
                             {"tracked_min_margin_px", 2}, {"camera_path_length_m", 0}, {"plan_time_ms", 0}};
  auto value = [&](const Group& g, const Cell& c) -> std::string {
    const Stat* s = stat(g, c.metric);
    if (s == nullptr || s->n == 0) return "-";
    const double v = c.which == 0 ? s->median : c.which == 1 ? s->p90 : s->worst;
    return Num(v, "%.4g");
  };
  {
    std::ostringstream md;
    md << "# " << MdEscape(info.suite_name) << "\n\n";
    if (info.partial) {
      md << "**Partial**: " << rows << " of " << info.cases_total
         << " cases (merged with --allow-partial; a shard is missing or incomplete).\n\n";
    }
    md << "| Planner | Options | Variant | Runs | Success | Max tracking error, median (px) | Max tracking error, "
          "p90 (px) | Planned margin, min (px) | Tracked margin, min (px) | Camera path, median (m) | Plan time, "
          "median (ms) |\n";
    md << "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const Group& g : groups) {
      md << "| " << MdEscape(g.planner) << " | " << MdEscape(g.options.empty() ? "-" : g.options) << " | "
         << MdEscape(g.variant) << " | " << g.runs << " | " << Num(100.0 * g.success / g.runs, "%.1f") << "% |";
      for (const Cell& c : cells_main) md << ' ' << value(g, c) << " |";
      md << '\n';
    }
    md << "\nSuccess: runs with status `success`. Medians and p90 over the runs where the metric is defined; "
          "margins: the minimum over the runs (docs/bench.md).\n";
    if (!WriteFileAtomically(dir + "/table.md", md.str(), error)) return false;

    std::ostringstream tex;
    tex << "% " << TexEscape(info.suite_name) << ": generated by vsplan bench (docs/bench.md). Needs \\usepackage{booktabs}.\n";
    tex << "\\begin{tabular}{lllrrrrrrrr}\n\\toprule\n";
    tex << "Planner & Options & Variant & Runs & Success (\\%) & \\multicolumn{2}{c}{Tracking error (px)} & "
           "\\multicolumn{2}{c}{Min margin (px)} & Path (m) & Plan time (ms) \\\\\n";
    tex << " & & & & & median & p90 & planned & tracked & median & median \\\\\n\\midrule\n";
    for (const Group& g : groups) {
      tex << TexEscape(g.planner) << " & " << TexEscape(g.options.empty() ? "-" : g.options) << " & "
          << TexEscape(g.variant) << " & " << g.runs << " & " << Num(100.0 * g.success / g.runs, "%.1f");
      for (const Cell& c : cells_main) tex << " & " << value(g, c);
      tex << " \\\\\n";
    }
    tex << "\\bottomrule\n\\end{tabular}\n";
    if (!WriteFileAtomically(dir + "/table.tex", tex.str(), error)) return false;
  }

  // manifest.json, written with a JSON library (any byte of a name or a path comes out as valid JSON).
  {
    using Json = nlohmann::ordered_json;
    auto parse_or_empty = [](const std::string& text) {
      Json j = Json::parse(text.empty() ? std::string("{}") : text, nullptr, /*allow_exceptions=*/false);
      return j.is_discarded() ? Json::object() : j;
    };
    auto finite_or_null = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
    const Json::error_handler_t replace = Json::error_handler_t::replace;
    Json js = Json::object();
    js["tool"] = "vsplan bench";
    js["suite"] = info.suite_name;
    js["suite_file"] = info.suite_file;
    js["cases_total"] = info.cases_total;
    js["cases_in_runs_csv"] = rows;
    js["cases_hash"] = info.cases_hash;
    js["partial"] = info.partial;
    js["shard"] = info.shard;
    if (!info.merged_from.empty()) js["merged_from"] = info.merged_from;
    js["jobs"] = info.jobs;
    js["started_utc"] = Utc(info.started, "%Y-%m-%dT%H:%M:%SZ");
    js["wall_time_s"] = finite_or_null(std::round(info.wall_time_s * 1e3) / 1e3);
    js["git_revision"] = GitRevision();
    js["build_type"] = BuildType();
    js["build_flags"] = BuildFlags();
#ifdef __VERSION__
    js["compiler"] = __VERSION__;
#else
    js["compiler"] = "unknown";
#endif
    js["libraries"] = parse_or_empty(Libraries());
    js["hostname"] = Hostname();
    js["cpu_model"] = CpuModel();
    js["hardware_concurrency"] = std::thread::hardware_concurrency();
    js["plan_time_limit_s"] = finite_or_null(info.plan_time_limit_s);
    js["seeds"] = parse_or_empty(info.seeds_json);
    js["suite_text"] = info.suite_text;
    // Invalid UTF-8 (a name in some other encoding) becomes U+FFFD instead of an exception or invalid JSON.
    if (!WriteFileAtomically(dir + "/manifest.json", js.dump(2, ' ', false, replace) + "\n", error)) return false;
  }
  return true;
}

}  // namespace vsplan
