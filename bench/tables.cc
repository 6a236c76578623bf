#include "bench/tables.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <thread>
#include <sstream>
#include <tuple>
#include <utility>

#include "bench/ompl_log.h"
#include "bench/runs_table.h"
#include "bench/stats.h"
#include "core/metrics.h"
#include "core/status.h"

namespace vsplan {

namespace {

std::string Num(double v, const char* fmt = "%.10g") { return CsvNumber(v, fmt); }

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

// The finite values of one metric over a cell's successful runs: their number and quartiles (NaN for none).
struct MetricStats {
  long n = 0;
  double q25 = NAN, q50 = NAN, q75 = NAN;
  double q90 = NAN, max = NAN;  // the tail: a success with a large excursion on the way shows here
};

// One cell of the tables: (scenario group, variant, planner configuration).
struct Cell {
  int group, variant, config;
  long n = 0, refused = 0, success = 0, plan_success = 0, over_budget = 0;
  std::map<Status, long> statuses;
  std::vector<MetricStats> stats;  // per metric, over the successful runs
  std::vector<int> success_rows;   // while the cells are made: the rows of the successful runs
};

// The metrics of table.md / table.tex, in order, with their column titles.
const char* const kTableMetrics[] = {"max_tracking_error_px", "tracked_min_margin_px", "planned_min_margin_px",
                                     "camera_path_length_m", "plan_time_ms"};
const char* const kTableTitles[] = {"Max tracking error", "Tracked margin", "Planned margin", "Camera path",
                                    "Plan time"};

std::string Arrow(const MetricSpec* m) {
  if (m == nullptr) return "";
  return m->direction == Direction::kHigherIsBetter ? "higher is better"
         : m->direction == Direction::kLowerIsBetter ? "lower is better"
                                                     : "";
}

// "median [q25, q75]" ("-" for no value, the value alone for one).
std::string MedianIqr(const MetricStats& v) {
  if (v.n == 0) return "-";
  if (v.n == 1) return Num(v.q50, "%.4g");
  return Num(v.q50, "%.4g") + " [" + Num(v.q25, "%.4g") + ", " + Num(v.q75, "%.4g") + "]";
}

std::string Percent(double x) { return Num(100.0 * x, "%.1f"); }

// Where a planner's cost on a problem comes from, for the performance profiles: a metric and how a run's
// value becomes a cost (smaller is better). Failures (any status but success) are infinite.
struct ProfileMetric {
  const char* metric;
  bool invert;   // margins: cost = 1 / margin (a margin <= 0 is a failure)
  double floor;  // costs below it are raised to it, so that a zero best cost does not make every ratio infinite
};
constexpr ProfileMetric kProfileMetrics[] = {{"plan_time_ms", false, 1e-3},
                                             {"camera_path_length_m", false, 1e-6},
                                             {"max_tracking_error_px", false, 1e-3},
                                             {"tracked_min_margin_px", true, 1e-6}};

// The index of metric `name` in runs.csv, -1 if absent.
int MetricIndex(const Runs& runs, const std::string& name) {
  const auto it = std::find(runs.metric_names.begin(), runs.metric_names.end(), name);
  return it == runs.metric_names.end() ? -1 : static_cast<int>(it - runs.metric_names.begin());
}

double Rate(long k, long n) { return n > 0 ? static_cast<double>(k) / static_cast<double>(n) : NAN; }

// The cells, in suite order (group, then variant, then configuration), with their metrics' quartiles: each
// (cell, metric) sorted in turn in one scratch vector, so that no cell keeps a copy of its values.
std::vector<Cell> MakeCells(const Runs& runs) {
  const size_t M = runs.metric_names.size();
  const int over_budget = MetricIndex(runs, "over_budget");
  std::vector<Cell> cells;
  std::map<std::tuple<int, int, int>, size_t> cell_at;
  for (const auto& r : runs.rows) {
    const auto key = std::make_tuple(r.group, r.variant, r.config);
    auto it = cell_at.find(key);
    if (it == cell_at.end()) {
      it = cell_at.emplace(key, cells.size()).first;
      Cell c;
      c.group = r.group;
      c.variant = r.variant;
      c.config = r.config;
      cells.push_back(std::move(c));
    }
    Cell& c = cells[it->second];
    ++c.n;
    if (over_budget >= 0 && r.m[static_cast<size_t>(over_budget)] > 0.5) ++c.over_budget;
    ++c.statuses[r.status];
    if (r.status == Status::kInvalidInput) {
      ++c.refused;
      continue;
    }
    c.plan_success += r.plan_status == Status::kSuccess && r.plan_ok;
    if (r.status != Status::kSuccess) continue;
    ++c.success;
    c.success_rows.push_back(static_cast<int>(&r - runs.rows.data()));
  }
  std::stable_sort(cells.begin(), cells.end(), [](const Cell& a, const Cell& b) {
    return std::make_tuple(a.group, a.variant, a.config) < std::make_tuple(b.group, b.variant, b.config);
  });
  std::vector<double> v;
  for (Cell& c : cells) {
    c.stats.resize(M);
    for (size_t k = 0; k < M; ++k) {
      v.clear();
      for (int i : c.success_rows) {
        const double x = runs.rows[static_cast<size_t>(i)].m[k];
        if (std::isfinite(x)) v.push_back(x);
      }
      std::sort(v.begin(), v.end());
      c.stats[k] = {static_cast<long>(v.size()), Quantile(v, 0.25), Quantile(v, 0.5), Quantile(v, 0.75),
                    Quantile(v, 0.9), v.empty() ? NAN : v.back()};
    }
    std::vector<int>().swap(c.success_rows);
  }
  return cells;
}

// summary.csv: one row per cell; rates over the runs that were not refused; metrics over the successes.
std::string SummaryCsv(const Runs& runs, const std::vector<Cell>& cells) {
  std::ostringstream os;
  os << "scenario_group,variant,planner,options,n,refused,success,success_rate,success_ci95_lo,success_ci95_hi,"
        "plan_success_rate,over_budget";
  for (Status s : AllStatuses()) os << ",status_" << ToString(s);
  for (const auto& m : runs.metric_names) os << ',' << m << "_n," << m << "_median," << m << "_q25," << m << "_q75";
  for (const auto& m : runs.metric_names) os << ',' << m << "_p90," << m << "_max";
  os << '\n';
  for (const Cell& c : cells) {
    const long evaluated = c.n - c.refused;
    const Interval ci = WilsonInterval(c.success, evaluated);
    os << CsvCell(runs.groups[c.group]) << ',' << CsvCell(runs.variants[c.variant]) << ','
       << CsvCell(runs.config_planner[c.config]) << ',' << CsvCell(runs.config_options[c.config]) << ',' << c.n << ','
       << c.refused << ',' << c.success << ',' << Num(Rate(c.success, evaluated)) << ','
       << (evaluated > 0 ? Num(ci.lo) : "") << ',' << (evaluated > 0 ? Num(ci.hi) : "") << ','
       << Num(Rate(c.plan_success, evaluated)) << ',' << c.over_budget;
    for (Status s : AllStatuses()) {
      const auto it = c.statuses.find(s);
      os << ',' << (it == c.statuses.end() ? 0 : it->second);
    }
    for (const MetricStats& v : c.stats) {
      os << ',' << v.n << ',' << Num(v.q50) << ',' << Num(v.q25) << ',' << Num(v.q75);
    }
    for (const MetricStats& v : c.stats) os << ',' << Num(v.q90) << ',' << Num(v.max);
    os << '\n';
  }
  return os.str();
}

// The head of table.md: the title, a partial merge, how to read the tables, the budget.
std::string TableMdHead(const Runs& runs, const ManifestInfo& info) {
  std::ostringstream md;
  md << "# " << MdEscape(info.suite_name) << "\n\n";
  if (info.partial) {
    md << "**Partial**: " << runs.rows.size() << " of " << info.cases_total
       << " cases (merged with --allow-partial; a shard is missing or incomplete).\n\n";
  }
  md << "One table per scenario (a file) or generated family. n: runs; refused: `invalid_input` (the planner "
        "declined the problem), excluded from the rates. Success: runs with status `success` among the others, "
        "with its Wilson 95 % interval. Tracking error of the successes: the 90th percentile and the largest "
        "max_tracking_error_px among the successful runs (a success with a large excursion on the way shows there). "
        "Metrics: median [q25, q75] over the successful runs. "
        "Other outcomes: the counts of every other status, and of the runs over the time budget.\n";
  if (info.budget_iterations > 0) {
    md << "\nBudget: deterministic, every planner got planner.max_iterations = " << info.budget_iterations
       << (info.budget_time_s > 0.0 ? " and planner.max_time_s = " + Num(info.budget_time_s) + " s" : std::string())
       << ".\n";
  } else if (info.budget_time_s > 0.0) {
    md << "\nBudget: time, every planner got planner.max_time_s = " << Num(info.budget_time_s)
       << " s; over budget: plan CPU time above it by more than max(10 ms, 5 %). Rows of time-bounded planners "
          "may depend on the machine's load.\n";
  } else {
    md << "\nBudget: each scenario's own planner.max_time_s (at most " << Num(info.plan_time_limit_s)
       << " s) and planner.max_iterations.\n";
  }
  return md.str();
}

// The head of one scenario group's table in table.md and table.tex.
void WriteGroupHead(const Runs& runs, int group, std::ostream& md, std::ostream& tex) {
  std::vector<bool> seen(static_cast<size_t>(runs.n_instances));
  long n_instances = 0;
  for (const auto& r : runs.rows) {
    if (r.group == group && !seen[static_cast<size_t>(r.instance)]) {
      seen[static_cast<size_t>(r.instance)] = true;
      ++n_instances;
    }
  }
  md << "\n## " << MdEscape(runs.groups[group]) << " (" << n_instances << " problem instance"
     << (n_instances == 1 ? "" : "s") << ")\n\n";
  md << "| Variant | Planner | Options | n | refused | Success [95 % CI] | Tracking error of the successes, p90 / max (px) | Other outcomes |";
  tex << "% " << TexEscape(runs.groups[group]) << "\n\\begin{tabular}{llrrrr";
  for (size_t k = 0; k < std::size(kTableMetrics); ++k) {
    const MetricSpec* s = FindMetricSpec(kTableMetrics[k]);
    md << ' ' << kTableTitles[k] << " (" << (s ? s->unit : "") << ", " << Arrow(s) << ") |";
    tex << 'r';
  }
  tex << "}\n\\toprule\n\\multicolumn{" << (6 + std::size(kTableMetrics)) << "}{l}{" << TexEscape(runs.groups[group])
      << "} \\\\\n";
  tex << "Variant & Planner & $n$ & Refused & Success (\\%) & Tracking error p90 / max (px)";
  for (size_t k = 0; k < std::size(kTableMetrics); ++k) {
    const MetricSpec* s = FindMetricSpec(kTableMetrics[k]);
    tex << " & " << kTableTitles[k] << " (" << TexEscape(s ? s->unit : "") << ")"
        << (s && s->direction == Direction::kHigherIsBetter ? " $\\uparrow$" : " $\\downarrow$");
  }
  tex << " \\\\\n\\midrule\n";
  md << "\n|---|---|---|---:|---:|---:|---:|---|";
  for (size_t k = 0; k < std::size(kTableMetrics); ++k) md << "---:|";
  md << '\n';
}

// One cell's row of table.md and table.tex.
void WriteCellRow(const Runs& runs, const Cell& c, std::ostream& md, std::ostream& tex) {
  const long evaluated = c.n - c.refused;
  const Interval ci = WilsonInterval(c.success, evaluated);
  std::string others;
  for (const auto& kv : c.statuses) {
    if (kv.first == Status::kSuccess || kv.first == Status::kInvalidInput) continue;
    others += (others.empty() ? "" : ", ") + std::string(ToString(kv.first)) + " " + std::to_string(kv.second);
  }
  if (c.over_budget > 0) others += (others.empty() ? "" : ", ") + std::string("over budget ") + std::to_string(c.over_budget);
  const std::string success = evaluated > 0 ? Percent(Rate(c.success, evaluated)) + " % [" + Percent(ci.lo) +
                                                  ", " + Percent(ci.hi) + "]"
                                            : "-";
  const int te = MetricIndex(runs, "max_tracking_error_px");
  const MetricStats* t = te < 0 ? nullptr : &c.stats[static_cast<size_t>(te)];
  const std::string tail = t == nullptr || t->n == 0 ? "-" : Num(t->q90, "%.4g") + " / " + Num(t->max, "%.4g");
  md << "| " << MdEscape(runs.variants[c.variant]) << " | " << MdEscape(runs.config_planner[c.config]) << " | "
     << MdEscape(runs.config_options[c.config].empty() ? "-" : runs.config_options[c.config]) << " | " << c.n
     << " | " << c.refused << " | " << success << " | " << tail << " | " << (others.empty() ? "-" : MdEscape(others)) << " |";
  tex << TexEscape(runs.variants[c.variant]) << " & " << TexEscape(runs.configs[c.config]) << " & " << c.n << " & "
      << c.refused << " & "
      << (evaluated > 0 ? Percent(Rate(c.success, evaluated)) + " [" + Percent(ci.lo) + ", " + Percent(ci.hi) + "]"
                        : std::string("-"))
      << " & " << TexEscape(tail);
  for (const char* m : kTableMetrics) {
    const int k = MetricIndex(runs, m);
    const std::string v = k < 0 ? "-" : MedianIqr(c.stats[static_cast<size_t>(k)]);
    md << ' ' << v << " |";
    tex << " & " << TexEscape(v);
  }
  md << '\n';
  tex << " \\\\\n";
}

// table.md and table.tex: one table per scenario group.
void MakeTables(const Runs& runs, const std::vector<Cell>& cells, const ManifestInfo& info, std::string* md_text,
                std::string* tex_text) {
  std::ostringstream md, tex;
  md << TableMdHead(runs, info);
  tex << "% " << TexEscape(info.suite_name) << ": generated by vsplan bench (docs/bench.md). Needs \\usepackage{booktabs}.\n";
  int group = -1;
  for (const Cell& c : cells) {
    if (c.group != group) {
      if (group >= 0) tex << "\\bottomrule\n\\end{tabular}\n\n";
      group = c.group;
      WriteGroupHead(runs, group, md, tex);
    }
    WriteCellRow(runs, c, md, tex);
  }
  if (group >= 0) tex << "\\bottomrule\n\\end{tabular}\n";
  md << "\nPaired comparisons (each pair of planner configurations on the cases both solved): paired.csv. "
        "Performance profiles: profiles.csv, anytime.csv (docs/bench.md).\n";
  *md_text = md.str();
  *tex_text = tex.str();
}

// The rows of one (group, variant), sorted by instance then configuration (a flat list: no map node per run).
using InstanceRows = std::vector<const Runs::Row*>;

// The row of configuration c among the rows [from, to) of one instance (the last one, if twice); null if none.
const Runs::Row* RowOf(const InstanceRows& rows, size_t from, size_t to, int c) {
  const Runs::Row* found = nullptr;
  for (size_t i = from; i < to; ++i) {
    if (rows[i]->config == c) found = rows[i];
  }
  return found;
}

// One row of paired.csv: configurations a and b on the instances of one (group, variant) that neither refused.
void WritePairRow(const Runs& runs, std::pair<int, int> group_variant, const InstanceRows& rows, int a, int b,
                  std::ostream& os) {
  long instances = 0, both = 0, a_only = 0, b_only = 0, neither = 0;
  std::vector<std::vector<double>> va(std::size(kTableMetrics)), vb(std::size(kTableMetrics));
  for (size_t from = 0, to = 0; from < rows.size(); from = to) {
    while (to < rows.size() && rows[to]->instance == rows[from]->instance) ++to;
    const Runs::Row *ra = RowOf(rows, from, to, a), *rb = RowOf(rows, from, to, b);
    if (ra == nullptr || rb == nullptr) continue;
    if (ra->status == Status::kInvalidInput || rb->status == Status::kInvalidInput) continue;
    ++instances;
    const bool sa = ra->status == Status::kSuccess, sb = rb->status == Status::kSuccess;
    both += sa && sb;
    a_only += sa && !sb;
    b_only += sb && !sa;
    neither += !sa && !sb;
    if (!(sa && sb)) continue;
    for (size_t k = 0; k < std::size(kTableMetrics); ++k) {
      const int m = MetricIndex(runs, kTableMetrics[k]);
      if (m < 0) continue;
      const double x = ra->m[static_cast<size_t>(m)], y = rb->m[static_cast<size_t>(m)];
      if (std::isfinite(x) && std::isfinite(y)) {
        va[k].push_back(x);
        vb[k].push_back(y);
      }
    }
  }
  os << CsvCell(runs.groups[static_cast<size_t>(group_variant.first)]) << ','
     << CsvCell(runs.variants[static_cast<size_t>(group_variant.second)]) << ',' << CsvCell(runs.configs[a]) << ','
     << CsvCell(runs.configs[b]) << ',' << instances << ',' << both << ',' << a_only << ',' << b_only << ','
     << neither;
  for (size_t k = 0; k < std::size(kTableMetrics); ++k) {
    std::sort(va[k].begin(), va[k].end());
    std::sort(vb[k].begin(), vb[k].end());
    os << ',' << Num(Quantile(va[k], 0.5)) << ',' << Num(Quantile(vb[k], 0.5));
  }
  os << '\n';
}

// paired.csv: for each (group, variant) and each pair of configurations, the cases both solved.
std::string PairedCsv(const Runs& runs) {
  std::ostringstream os;
  os << "scenario_group,variant,planner_a,planner_b,instances,both_success,a_only,b_only,neither";
  for (const char* m : kTableMetrics) os << ',' << m << "_median_a," << m << "_median_b";
  os << '\n';
  InstanceRows sorted;
  sorted.reserve(runs.rows.size());
  for (const auto& r : runs.rows) sorted.push_back(&r);
  std::stable_sort(sorted.begin(), sorted.end(), [](const Runs::Row* x, const Runs::Row* y) {
    return std::make_tuple(x->group, x->variant, x->instance, x->config) <
           std::make_tuple(y->group, y->variant, y->instance, y->config);
  });
  InstanceRows rows;
  for (size_t from = 0, to = 0; from < sorted.size(); from = to) {
    const std::pair<int, int> gv(sorted[from]->group, sorted[from]->variant);
    while (to < sorted.size() && std::make_pair(sorted[to]->group, sorted[to]->variant) == gv) ++to;
    rows.assign(sorted.begin() + static_cast<long>(from), sorted.begin() + static_cast<long>(to));
    std::set<int> configs;
    for (const Runs::Row* r : rows) configs.insert(r->config);
    for (int a : configs) {
      for (int b : configs) {
        if (b > a) WritePairRow(runs, gv, rows, a, b, os);
      }
    }
  }
  return os.str();
}

// Text formatted into `os` goes to `file` in pieces of about 64 KB (Flush), so that a large file is never whole
// in memory.
void Flush(std::ostringstream* os, AtomicFile* file, bool force = false) {
  if (!force && os->tellp() < (1 << 16)) return;
  file->Write(os->str());
  os->str("");
}

// profiles.csv: performance profiles over every problem instance of the suite (a refused or failed run is an
// infinite cost).
void ProfilesCsv(const Runs& runs, AtomicFile* file) {
  const size_t P = static_cast<size_t>(runs.n_instances), S = runs.configs.size();
  std::ostringstream os;
  os << "metric,planner,tau,rho\n";
  for (const ProfileMetric& pm : kProfileMetrics) {
    const int m = MetricIndex(runs, pm.metric);
    if (m < 0) continue;
    std::vector<std::vector<double>> cost(P, std::vector<double>(S, kFailed));
    for (const auto& r : runs.rows) {
      if (r.status != Status::kSuccess) continue;
      double v = r.m[static_cast<size_t>(m)];
      if (!std::isfinite(v)) continue;
      if (pm.invert) {
        if (v <= 0.0) continue;
        v = 1.0 / v;
      }
      cost[static_cast<size_t>(r.instance)][static_cast<size_t>(r.config)] = std::max(v, pm.floor);
    }
    const auto profiles = PerformanceProfiles(cost);
    for (size_t s = 0; s < S; ++s) {
      for (const ProfileStep& st : profiles[s]) {
        os << pm.metric << (pm.invert ? "_inverted" : "") << ',' << CsvCell(runs.configs[s]) << ',' << Num(st.tau)
           << ',' << Num(st.rho) << '\n';
        Flush(&os, file);
      }
    }
  }
  Flush(&os, file, true);
}

// anytime.csv: the fraction of instances solved within a plan time.
void AnytimeCsv(const Runs& runs, AtomicFile* file) {
  const size_t P = static_cast<size_t>(runs.n_instances), S = runs.configs.size();
  std::ostringstream any;
  any << "planner,plan_time_ms,fraction_solved\n";
  const int t = MetricIndex(runs, "plan_time_ms");
  for (size_t s = 0; s < S && t >= 0; ++s) {
    std::vector<double> times;
    for (const auto& r : runs.rows) {
      if (static_cast<size_t>(r.config) == s && r.status == Status::kSuccess &&
          std::isfinite(r.m[static_cast<size_t>(t)])) {
        times.push_back(r.m[static_cast<size_t>(t)]);
      }
    }
    std::sort(times.begin(), times.end());
    any << CsvCell(runs.configs[s]) << ",0,0\n";
    for (size_t i = 0; i < times.size(); ++i) {
      if (i + 1 < times.size() && times[i + 1] == times[i]) continue;
      any << CsvCell(runs.configs[s]) << ',' << Num(times[i]) << ',' << Num(static_cast<double>(i + 1) / P) << '\n';
      Flush(&any, file);
    }
  }
  Flush(&any, file, true);
}

// summary.csv, table.md, table.tex, paired.csv, profiles.csv and anytime.csv.
bool WriteTables(const std::string& dir, const ManifestInfo& info, const Runs& runs, std::string* error) {
  {
    const std::vector<Cell> cells = MakeCells(runs);
    std::string md, tex;
    MakeTables(runs, cells, info, &md, &tex);
    if (!WriteFileAtomically(dir + "/summary.csv", SummaryCsv(runs, cells), error) ||
        !WriteFileAtomically(dir + "/table.md", md, error) || !WriteFileAtomically(dir + "/table.tex", tex, error) ||
        !WriteFileAtomically(dir + "/paired.csv", PairedCsv(runs), error)) {
      return false;
    }
  }
  for (const auto& [name, write] : {std::pair<const char*, void (*)(const Runs&, AtomicFile*)>{"profiles.csv", ProfilesCsv},
                                    {"anytime.csv", AnytimeCsv}}) {
    AtomicFile file(dir + "/" + name);
    write(runs, &file);
    if (!file.Commit(error)) return false;
  }
  return true;
}

}  // namespace

bool WriteDerivedFiles(const std::string& dir, const ManifestInfo& info, std::string* error) {
  Runs runs;
  if (!ReadRuns(dir + "/runs.csv", &runs, error)) return false;
  // The OMPL logs (every metric of every run) are formatted on a second thread while the tables are made, when
  // the run had several jobs; the files are the same either way, and an error of the tables is reported first.
  bool ompl_ok = true;
  std::string ompl_error;
  const auto ompl = [&] { ompl_ok = WriteOmplLogs(dir, info, runs, &ompl_error); };
  struct Joined {  // joined on every path out, an exception of the tables included
    std::thread thread;
    ~Joined() {
      if (thread.joinable()) thread.join();
    }
  } ompl_thread;
  if (info.jobs > 1) ompl_thread.thread = std::thread(ompl);
  const bool tables_ok = WriteTables(dir, info, runs, error);
  if (ompl_thread.thread.joinable()) {
    ompl_thread.thread.join();
  } else if (tables_ok) {
    ompl();
  }
  if (!tables_ok) return false;
  if (!ompl_ok) {
    *error = ompl_error;
    return false;
  }
  return WriteManifest(dir, info, static_cast<long>(runs.rows.size()), error);
}

}  // namespace vsplan
