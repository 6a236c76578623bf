// CSV cells and lines (RFC 4180) and the columns of runs.csv.
#pragma once

#include <string>
#include <vector>

namespace vsplan {

// A CSV cell, quoted (RFC 4180) when it holds a comma, a double quote, CR or LF.
std::string CsvCell(const std::string& s);
// Splits one CSV line (without its newline); false on an unterminated quote.
bool CsvSplit(const std::string& line, std::vector<std::string>* cells);

// A number as the CSV files write it: the shortest form that reads back as the same double (ShortestNumber,
// core/text.h); "" for NaN and infinities.
std::string CsvNumber(double v);
// The same with a printf format (a rounded figure for a table, e.g. "%.4g"); "" for NaN and infinities.
std::string CsvNumber(double v, const char* fmt);

// runs.csv columns: case_id, suite, scenario_group (the suite item: a file's stem or a family), scenario (the
// instance), planner, options, variant, repetition, seed (the case's seed), noise_seed, every
// RunSummary::Columns() name in order, message.
std::vector<std::string> RunsHeader();
constexpr int kRunsFixedColumns = 10;  // case_id .. noise_seed
// The columns whose values depend on the machine and its load (plan_time_ms, plan_cpu_ms, sim_time_ms,
// sim_cpu_ms, over_budget, anything *wall*):
// the only ones allowed to differ between two runs of the same cases.
bool IsTimingColumn(const std::string& name);

}  // namespace vsplan
