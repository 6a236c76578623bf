#include "bench/csv.h"

#include <cmath>
#include <cstdio>

#include "core/metrics.h"
#include "core/text.h"

namespace vsplan {

std::string CsvNumber(double v) { return ShortestNumber(v); }

std::string CsvNumber(double v, const char* fmt) {
  if (!std::isfinite(v)) return "";
  char buf[40];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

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
  std::vector<std::string> h = {"case_id", "suite",   "scenario_group", "scenario", "planner",
                                "options", "variant", "repetition",     "seed",     "noise_seed"};
  for (const auto& kv : RunSummary().Columns()) h.push_back(kv.first);
  h.push_back("message");
  return h;
}

bool IsTimingColumn(const std::string& name) {
  return name == "plan_time_ms" || name == "sim_time_ms" || name == "plan_cpu_ms" || name == "sim_cpu_ms" ||
         name == "over_budget" || name.find("wall") != std::string::npos;
}

}  // namespace vsplan
