// The numbers of the CSV files (issue 13): the shortest form that reads back as the very same double, the
// empty cell for NaN and the infinities, and the metrics of a runs.csv row exact when parsed back.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <type_traits>
#include <unistd.h>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "bench/csv.h"
#include "bench/runner.h"
#include "bench/runs_table.h"
#include "core/metrics.h"
#include "core/planner.h"
#include "core/scenario.h"
#include "core/text.h"
#include "pipeline/run.h"
#include "test_util.h"

namespace vsplan {
namespace {

std::uint64_t Bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

double FromBits(std::uint64_t b) {
  double v;
  std::memcpy(&v, &b, sizeof v);
  return v;
}

// strtod of the whole text, as bench/runs_table.cc reads a cell.
double Parse(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  EXPECT_EQ(*end, '\0') << s;
  return v;
}

TEST(CsvNumber, EveryFiniteDoubleReadsBackBitIdentical) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int tested = 0;
  for (int k = 0; k < 200000; ++k) {
    // Random bit patterns (every exponent, subnormals included) and ordinary values of every scale.
    const double v = (k % 2 == 0) ? FromBits(rng()) : unit(rng) * std::pow(10.0, static_cast<int>(rng() % 40) - 20);
    if (!std::isfinite(v)) continue;
    const std::string s = CsvNumber(v);
    ASSERT_EQ(Bits(Parse(s)), Bits(v)) << s;
    ASSERT_LE(s.size(), 24u) << s;
    ++tested;
  }
  EXPECT_GT(tested, 190000);
}

TEST(CsvNumber, SubnormalsAndEdgesReadBackBitIdentical) {
  const double cases[] = {0.0,
                          -0.0,
                          std::numeric_limits<double>::denorm_min(),
                          -std::numeric_limits<double>::denorm_min(),
                          FromBits(0x000fffffffffffffull),  // the largest subnormal
                          std::numeric_limits<double>::min(),
                          std::numeric_limits<double>::max(),
                          -std::numeric_limits<double>::max(),
                          std::numeric_limits<double>::epsilon(),
                          1.0 + std::numeric_limits<double>::epsilon(),
                          0.1,
                          1e22,
                          1e23,
                          123456789012345678.0};
  for (double v : cases) {
    const std::string s = CsvNumber(v);
    EXPECT_EQ(Bits(Parse(s)), Bits(v)) << s;
  }
  // The shortest form: no digit more than needed.
  EXPECT_EQ(CsvNumber(0.1), "0.1");
  EXPECT_EQ(CsvNumber(2.0), "2");
  EXPECT_EQ(CsvNumber(-0.0), "-0");
  EXPECT_EQ(CsvNumber(1e22), "1e+22");
  EXPECT_EQ(CsvNumber(std::numeric_limits<double>::denorm_min()), "5e-324");
}

TEST(CsvNumber, NanAndInfinitiesAreEmptyCells) {
  EXPECT_EQ(CsvNumber(std::numeric_limits<double>::quiet_NaN()), "");
  EXPECT_EQ(CsvNumber(-std::numeric_limits<double>::quiet_NaN()), "");
  EXPECT_EQ(CsvNumber(std::numeric_limits<double>::infinity()), "");
  EXPECT_EQ(CsvNumber(-std::numeric_limits<double>::infinity()), "");
  std::string s = "x";
  AppendShortestNumber(std::numeric_limits<double>::infinity(), &s);
  EXPECT_EQ(s, "x");
  // A printf format still rounds on purpose (the tables' figures).
  EXPECT_EQ(CsvNumber(0.123456, "%.3g"), "0.123");
  EXPECT_EQ(CsvNumber(std::numeric_limits<double>::quiet_NaN(), "%.3g"), "");
}

// The metrics of a row of runs.csv are the run's values exactly (they were rounded to 10 digits before).
TEST(CsvNumber, RunsRowMetricsAreExact) {
  const Scenario sc = testing_util::LoadPaperScenario("known_planar");
  std::string error;
  RunOutput run;
  ASSERT_TRUE(RunScenario(sc, BuiltinRegistry(), "", &run, &error)) << error;
  const RunSummary& s = run.summary;
  const double values[] = {s.planned_min_margin_px, s.tracked_min_margin_px, s.max_tracking_error_px,
                           s.rms_tracking_error_px,  s.final_error_px,        s.camera_path_length_m,
                           s.camera_rotation_deg,    s.straightness,          s.max_twist_error};
  const auto columns = s.Columns();
  const char* names[] = {"planned_min_margin_px", "tracked_min_margin_px", "max_tracking_error_px",
                         "rms_tracking_error_px", "final_error_px",        "camera_path_length_m",
                         "camera_rotation_deg",   "straightness",          "max_twist_error"};
  for (size_t k = 0; k < sizeof names / sizeof names[0]; ++k) {
    std::string cell;
    for (const auto& kv : columns) {
      if (kv.first == names[k]) cell = kv.second;
    }
    ASSERT_TRUE(std::isfinite(values[k])) << names[k];
    EXPECT_EQ(Bits(Parse(cell)), Bits(values[k])) << names[k] << " = " << cell;
  }
}

// CsvSplit as it was written first (character by character), the reference for the faster one.
bool ReferenceCsvSplit(const std::string& line, std::vector<std::string>* cells) {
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

// The splitter that reuses its cells' strings gives the reference's cells on every line, odd quoting included
// (random lines over a small alphabet, the cells vector carried from line to line as the readers do).
TEST(CsvSplit, SameCellsAsTheReferenceOnRandomLines) {
  std::mt19937_64 rng(13);
  const char alphabet[] = {'a', 'b', ',', '"', ' ', 'x', ',', '"'};
  std::vector<std::string> cells, expected;
  for (int t = 0; t < 200000; ++t) {
    std::string line(rng() % 12, ' ');
    for (char& c : line) c = alphabet[rng() % sizeof alphabet];
    const bool ok = ReferenceCsvSplit(line, &expected);
    ASSERT_EQ(CsvSplit(line, &cells), ok) << line;
    if (ok) {
      ASSERT_EQ(cells, expected) << line;
    }
  }
  for (const std::string& line : {std::string(""), std::string(","), std::string("\"\""), std::string("\"a,b\",c"),
                                  std::string("a\"b,\"\"\"\",\"\"x\"")}) {
    ASSERT_TRUE(ReferenceCsvSplit(line, &expected));
    ASSERT_TRUE(CsvSplit(line, &cells));
    EXPECT_EQ(cells, expected) << line;
  }
}

// The tables' formats ("%.Ng", "%.Nf", written by std::to_chars) print exactly what snprintf prints.
TEST(CsvNumber, TableFormatsAreSnprintfs) {
  std::mt19937_64 rng(17);
  for (int t = 0; t < 200000; ++t) {
    const std::uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    if (t % 2 == 1) v = std::ldexp(static_cast<double>(rng() >> 11), static_cast<int>(rng() % 80) - 60) * ((rng() & 1) ? -1 : 1);
    if (t % 7 == 0) v = std::round(v * 1e4) / 1e4;  // ties and trailing zeros
    if (!std::isfinite(v)) continue;
    for (const char* fmt : {"%.10g", "%.4g", "%.1f", "%.3g", "%.12g", "%.2f"}) {
      char buf[512];
      std::snprintf(buf, sizeof buf, fmt, v);
      if (std::strlen(buf) >= 40) continue;  // CsvNumber's buffer: the tables never print such numbers
      ASSERT_EQ(CsvNumber(v, fmt), buf) << fmt << " of " << v;
    }
  }
}

// runs.csv read back for the derived files keeps no heap of its own per row (the summary of 1k and 10k cases
// takes about the same memory): a row is trivially copyable (no string, no vector), the metrics one flat array
// allocated once for the rows counted, and the instances only counted.
TEST(RunsTable, RowsKeepNoHeapOfTheirOwn) {
  static_assert(std::is_trivially_copyable<Runs::Row>::value, "a row of the runs table owns no heap memory");
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("vsplan-runs-table-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string suite = (dir / "s.yaml").string();
  std::ofstream(suite) << "name: s\nscenarios:\n  - family: random_displacement\n    count: 30\n"
                          "planners:\n  - name: ibvs_classic\n  - name: potential_field\n";
  BenchOptions o;
  o.suite_path = suite;
  o.out_dir = (dir / "out").string();
  o.jobs = 2;
  std::ostringstream out, err;
  ASSERT_EQ(RunBench(o, BuiltinRegistry(), out, err), 0) << err.str();
  Runs runs;
  std::string error;
  ASSERT_TRUE(ReadRuns(o.out_dir + "/runs.csv", &runs, &error)) << error;
  const size_t M = runs.metric_names.size();
  ASSERT_EQ(runs.rows.size(), 60u);
  EXPECT_EQ(runs.rows.capacity(), runs.rows.size());
  EXPECT_EQ(runs.values.size(), 60u * M);
  EXPECT_EQ(runs.values.capacity(), runs.values.size());
  EXPECT_EQ(runs.n_instances, 30);
  for (size_t i = 0; i < runs.rows.size(); ++i) EXPECT_EQ(runs.rows[i].m, runs.values.data() + i * M);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vsplan
