#include "bench/csv.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <system_error>

#include "core/metrics.h"
#include "core/text.h"

namespace vsplan {

std::string CsvNumber(double v) { return ShortestNumber(v); }

std::string CsvNumber(double v, const char* fmt) {
  if (!std::isfinite(v)) return "";
  char buf[40];
  // "%.Ng" and "%.Nf" (every format the tables use) by std::to_chars, which the standard defines as printf's
  // output in the C locale, several times faster (the OMPL logs write every metric of every run so); any
  // other format by snprintf.
  if (fmt[0] == '%' && fmt[1] == '.' && fmt[2] >= '0' && fmt[2] <= '9') {
    int precision = fmt[2] - '0';
    size_t k = 3;
    if (fmt[k] >= '0' && fmt[k] <= '9') precision = 10 * precision + (fmt[k++] - '0');
    if ((fmt[k] == 'g' || fmt[k] == 'f') && fmt[k + 1] == '\0') {
      const auto r = std::to_chars(buf, buf + sizeof buf, v,
                                   fmt[k] == 'g' ? std::chars_format::general : std::chars_format::fixed, precision);
      if (r.ec == std::errc()) return std::string(buf, r.ptr);
    }
  }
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
  // The cells are assigned into the strings already in *cells (their capacity reused from line to line); an
  // unquoted cell is one copy of the text up to the next comma.
  size_t n = 0, i = 0;
  const size_t len = line.size();
  for (;;) {
    if (n == cells->size()) cells->emplace_back();
    std::string& cur = (*cells)[n++];
    if (i < len && line[i] == '"') {
      // A quoted cell: "" is a quote inside it; after the closing quote the text up to the comma is kept as
      // it is (a quote there included).
      cur.clear();
      bool quoted = true;
      for (++i; i < len; ++i) {
        const char c = line[i];
        if (quoted && c == '"') {
          if (i + 1 < len && line[i + 1] == '"') {
            cur += '"';
            ++i;
          } else {
            quoted = false;
          }
        } else if (!quoted && c == ',') {
          break;
        } else {
          cur += c;
        }
      }
      if (quoted) {
        cells->resize(n);
        return false;
      }
    } else {
      const size_t comma = line.find(',', i);
      const size_t stop = comma == std::string::npos ? len : comma;
      cur.assign(line, i, stop - i);
      i = stop;
    }
    if (i >= len) break;
    ++i;  // the comma
  }
  cells->resize(n);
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
