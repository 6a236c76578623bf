#include "bench/runs_table.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <unordered_map>

#include "bench/csv.h"
#include "bench/suite.h"
#include "core/metrics.h"

namespace vsplan {

namespace {

bool ParseCell(const std::string& s, double* v) {
  if (s.empty()) return false;
  // std::from_chars (correctly rounded, as strtod) for the numbers the writers produce; strtod for anything
  // else (a sign, spaces, hexadecimal, a value out of range), so that every cell reads as before.
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *v);
  if (r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(*v)) return true;
  char* e = nullptr;
  *v = std::strtod(s.c_str(), &e);
  return e != s.c_str() && *e == '\0' && std::isfinite(*v);
}

int Intern(std::vector<std::string>* v, std::map<std::string, int>* at, const std::string& s) {
  const auto it = at->find(s);
  if (it != at->end()) return it->second;
  at->emplace(s, static_cast<int>(v->size()));
  v->push_back(s);
  return static_cast<int>(v->size()) - 1;
}

}  // namespace

bool ReadRuns(const std::string& path, Runs* runs, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::vector<std::string> header, cells;
  if (!in || !std::getline(in, line) || !CsvSplit(line, &header)) {
    *error = path + ": cannot read";
    return false;
  }
  auto col = [&](const std::string& name) -> int {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  const int c_id = col("case_id"), c_group = col("scenario_group"), c_scenario = col("scenario"),
            c_planner = col("planner"), c_options = col("options"), c_variant = col("variant"),
            c_rep = col("repetition"), c_seed = col("seed"), c_status = col("status"),
            c_plan_status = col("plan_status"), c_plan_check = col("plan_check");
  if (std::min({c_id, c_group, c_scenario, c_planner, c_options, c_variant, c_rep, c_seed, c_status, c_plan_status,
                c_plan_check}) < 0) {
    *error = path + ": unexpected header";
    return false;
  }
  std::vector<int> metric_cols;
  for (const MetricSpec& m : MetricSpecs()) {
    if (std::string(m.kind) == "status") continue;
    const int c = col(m.name);
    if (c < 0) {
      *error = path + ": no column " + m.name;
      return false;
    }
    metric_cols.push_back(c);
    runs->metric_names.push_back(m.name);
  }
  {
    // The rows counted first (newlines after the header), so that the arrays are allocated once, exactly.
    std::ifstream count(path, std::ios::binary);
    std::vector<char> buf(1 << 16);
    long lines = 0;
    while (count.read(buf.data(), static_cast<std::streamsize>(buf.size())) || count.gcount() > 0) {
      lines += std::count(buf.data(), buf.data() + count.gcount(), '\n');
    }
    const size_t n = static_cast<size_t>(std::max(0L, lines - 1));
    runs->rows.reserve(n);
    runs->values.reserve(n * metric_cols.size());
  }
  std::map<std::string, int> g_at, v_at, c_at;
  std::unordered_map<std::string, int> i_at;  // while reading only: (scenario, variant, repetition) -> instance
  std::string instance;
  const size_t M = metric_cols.size();
  long k = 0;
  while (std::getline(in, line)) {
    ++k;
    if (!CsvSplit(line, &cells) || cells.size() != header.size()) {
      *error = path + ": row " + std::to_string(k) + " does not have " + std::to_string(header.size()) + " cells";
      return false;
    }
    Runs::Row r;
    r.group = Intern(&runs->groups, &g_at, cells[c_group]);
    r.variant = Intern(&runs->variants, &v_at, cells[c_variant]);
    const std::string config = cells[c_planner] + (cells[c_options].empty() ? "" : "[" + cells[c_options] + "]");
    const size_t before = runs->configs.size();
    r.config = Intern(&runs->configs, &c_at, config);
    if (runs->configs.size() > before) {
      runs->config_planner.push_back(cells[c_planner]);
      runs->config_options.push_back(cells[c_options]);
    }
    // A problem instance: the same scenario, variant and repetition across planner configurations.
    instance = cells[c_scenario] + '\n' + cells[c_variant] + '\n' + cells[c_rep];
    r.instance = i_at.try_emplace(instance, static_cast<int>(i_at.size())).first->second;
    r.index = CaseIndexFromId(cells[c_id]);
    r.repetition = std::atol(cells[c_rep].c_str());
    r.seed = std::strtoull(cells[c_seed].c_str(), nullptr, 10);
    if (!FromString(cells[c_status], &r.status) || !FromString(cells[c_plan_status], &r.plan_status)) {
      *error = path + ": row " + std::to_string(k) + ": unknown status '" + cells[c_status] + "'";
      return false;
    }
    r.plan_ok = cells[c_plan_check] == "ok" || cells[c_plan_check] == "none";
    r.m = nullptr;
    for (int c : metric_cols) {
      double v = NAN;
      if (!ParseCell(cells[c], &v)) v = NAN;
      runs->values.push_back(v);
    }
    runs->rows.push_back(r);
  }
  runs->n_instances = static_cast<long>(i_at.size());
  for (size_t i = 0; i < runs->rows.size(); ++i) runs->rows[i].m = runs->values.data() + i * M;
  return true;
}


}  // namespace vsplan
