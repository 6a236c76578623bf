// Generated scenario families for benchmark suites (docs/bench.md, "Generated families").
//
// A family turns (seed, index, parameters) into one scenario file (YAML text). Every random draw of case
// `index` comes from its own std::mt19937_64 seeded by (seed, index) through std::seed_seq, and the uniform
// numbers are taken from the generator's raw bits (not std::uniform_real_distribution, whose output is
// implementation-defined), so a case depends on nothing but its seed, its index and the parameters, on any
// standard library. `vsplan generate` writes the same text that a suite runs.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace vsplan {

struct Scenario;

// The family names: random_displacement, optical_axis_rotation.
std::vector<std::string> FamilyNames();

// The parameters a family accepts (besides count and seed), with their default values as text.
// Empty for an unknown family.
std::vector<std::pair<std::string, std::string>> FamilyParameterDefaults(const std::string& family);

// A family with its parameters read and checked.
struct FamilyConfig {
  std::string family;
  std::uint64_t seed = 1;
  long count = 1;  // number of cases (optical_axis_rotation: the number of angles of the sweep)
  std::map<std::string, double> values;  // every parameter of the family, defaults filled in
  // The parameters as given (key, value text), in the order given: for messages and the `generate` command
  // line that reproduces a case.
  std::vector<std::pair<std::string, std::string>> given;
};

// Checks `params` (key -> value text, e.g. from a suite item or `--param k=v`) against the family's keys and
// fills *out. On failure returns false with *error = "KEY: problem" (KEY is the parameter name, or `family`).
bool MakeFamilyConfig(const std::string& family, std::uint64_t seed, long count,
                      const std::vector<std::pair<std::string, std::string>>& params, FamilyConfig* out,
                      std::string* error);

// The scenario name of case `index`: FAMILY_sSEED_iINDEX.
std::string GeneratedCaseName(const FamilyConfig& config, long index);

// Writes case `index` (0 <= index < count) as a scenario file that LoadScenario reads: explicit keys, numbers
// with %.17g. Returns false with *error when the index is out of range or no draw satisfied the margins
// within max_draws tries.
bool GenerateCaseYaml(const FamilyConfig& config, long index, std::string* yaml, std::string* error);

// Case `index` as the Scenario that LoadScenarioFromString(yaml, source, {}) reads from GenerateCaseYaml's text,
// bit for bit (tests/bench_test.cc, GeneratedScenarioIsTheLoadedText), without writing or parsing the text:
// what a suite's workers run. Same failures as GenerateCaseYaml; a scenario the loader's checks refuse
// (Scenario::IsValid) fails with "SOURCE: KEY: problem" (LoadScenarioFromString's message) and *refused set.
bool GenerateCaseScenario(const FamilyConfig& config, long index, const std::string& source, Scenario* scenario,
                          std::string* error, bool* refused = nullptr);

}  // namespace vsplan
