// Benchmark suites (docs/bench.md): a YAML file naming scenarios (files or generated families), planner
// configurations (options and option grids), variants (sets of scenario overrides) and repetitions, expanded
// into a deterministic list of cases with stable ids.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bench/generate.h"
#include "core/options.h"
#include "core/planner.h"
#include "core/scenario.h"

namespace vsplan {

struct SuiteScenario {
  // Either a file (path resolved against the suite's folder; its text is read once, when the suite is
  // loaded) or a generated family.
  bool is_family = false;
  std::string path, text;  // file
  FamilyConfig family;     // family (count, seed, parameters)
  std::string label;       // the file's stem or the family name, as used in case ids
  // `options` of a file item: planner options for this scenario, given to each planner of the suite that has
  // the key (e.g. the hard image margin min_margin_px of the OMPL and NLopt planners); a planner item's own
  // options win.
  Options planner_options;
  long instances() const { return is_family ? family.count : 1; }
};

struct SuitePlanner {
  std::string name;
  Options options;   // `options` plus one combination of `grid` (the suite's part of the planner options)
  std::string label; // name, or name.gK (K from 1) when the item's grid has several combinations
  int item = 0;      // its item in the file's `planners` list (from 0)
};

struct SuiteVariant {
  std::string name;
  std::vector<std::string> overrides;  // "key.path=value", applied like `vsplan run --set`, in file order
};

struct Suite {
  std::string path;  // the suite file as given
  std::string text;  // its contents (kept for manifest.json)
  std::string name;
  std::string description;
  bool has_seed = false;     // `seed` given: noise.seed = seed + repetition (else the scenario's + repetition)
  std::uint64_t seed = 0;
  int repetitions = 1;
  std::vector<SuiteScenario> scenarios;
  std::vector<SuitePlanner> planners;  // the grids expanded, in file order
  std::vector<SuiteVariant> variants;  // default: one variant `nominal` without overrides
  double plan_time_limit_s = 0.0;      // max planner.max_time_s over the cases (set by ValidateSuiteCases)
  double time_s = 0.0;                 // `time_s`: planner.max_time_s of every case (0: each scenario's own)
  long max_iterations = 0;             // `max_iterations`: planner.max_iterations of every case (0: the scenario's)
};

// One case: (scenario instance, planner configuration, variant, repetition). Cases are numbered in the
// order: scenario item, instance (family index), planner configuration, variant, repetition (the last
// varies fastest).
struct BenchCase {
  long index = 0;
  int item = 0;        // Suite::scenarios
  long instance = 0;   // the family's case index (0 for a file)
  int planner = 0;     // Suite::planners
  int variant = 0;     // Suite::variants
  int repetition = 0;
};

// Reads and checks the suite file. Checks every key (unknown keys, types, bounds), the planner names and
// options against `registry`, and reads the scenario files. Does not load the scenarios (ValidateSuiteCases
// does). On failure returns false with one line "FILE: KEY: problem".
bool LoadSuite(const std::string& path, const Registry& registry, Suite* suite, std::string* error);
// The same from text; `path` names the source in messages and relative `file:` entries are resolved against
// its folder.
bool LoadSuiteFromString(const std::string& text, const std::string& path, const Registry& registry, Suite* suite,
                         std::string* error);

// The documented maximum of CaseCount (scenario instances x planner configurations x variants x repetitions),
// checked by LoadSuite.
constexpr long kMaxSuiteCases = 1000000000L;
long CaseCount(const Suite& suite);
BenchCase CaseAt(const Suite& suite, long index);
// The index of the k-th case to run when one process runs the whole suite (no shards): each problem instance's
// cases stay together, and its planner configurations run in an order shuffled per instance (a Fisher-Yates
// shuffle drawn from SeedMix(instance, j)), so that no configuration always runs right after the same other
// one. In the file's order a configuration that follows one without a plan (pbvs, ibvs_classic) paid about
// 15 % more plan time than the same configuration later in the list (given_displacement, 200 cases; a rotated
// order keeps those neighbours, so it did not help). A bijection of [0, CaseCount); rows and seeds depend on
// the index only and runs.csv is written sorted by index, so only the timing columns can see the order.
long ExecutionIndex(const Suite& suite, long k);
// "000012-known_planar-potential_field-err20-r0": the zero-padded index (6 digits, more for a suite of a
// million cases or more) then the labels; sorting ids as strings sorts the cases in suite order.
std::string CaseId(const Suite& suite, const BenchCase& c);
// The index at the front of a case id; -1 if the id does not start with digits and '-'.
long CaseIndexFromId(const std::string& id);

// The seeds of a case (docs/bench.md, "Seeds"), all from one documented mix (SeedMix: SplitMix64's finaliser;
// SeedOfText: FNV-1a 64 of a label):
//   noise     = mix(mix(mix(mix(base, text(scenario item)), instance), text(variant)), repetition)
//   case_seed = mix(noise, text(planner configuration label))
//   planner   = 1 + case_seed mod (2^31 - 2)   (the `seed` option of a randomised planner)
// base: the suite's `seed`, else the scenario's own noise.seed. The noise seed leaves the planner out on purpose
// (common random numbers): every planner configuration meets the same noise on the same problem instance,
// so their paired comparison is not blurred by the noise; different repetitions get different streams.
struct CaseSeeds {
  std::uint64_t noise = 0;
  std::uint64_t case_seed = 0;
  int planner = 1;
};
std::uint64_t SeedMix(std::uint64_t h, std::uint64_t x);
std::uint64_t SeedOfText(const std::string& s);
CaseSeeds CaseSeedsOf(const Suite& suite, const BenchCase& c, std::uint64_t scenario_noise_seed);

// The scenario of a case as it runs: the file (or generated text) loaded with the variant's overrides, then
// noise.seed = the case's noise seed (CaseSeeds), then the planner swapped (keeping the scenario's options that
// the planner accepts), a randomised planner's `seed` set to the case's, and the suite's options set on top.
// Same result as
//   vsplan run FILE --planner NAME --set <variant overrides> --set noise.seed=NOISE --set planner.options.K=V
// *seeds (when given) receives the case's seeds.
bool BuildCaseScenario(const Suite& suite, const BenchCase& c, const Registry& registry, Scenario* sc,
                       std::string* error, CaseSeeds* seeds = nullptr);

// Loads every (scenario instance, variant) and builds every planner on it, so that a bad override, a bad
// generated family or a bad option stops the suite before anything runs; a family only for its first
// kEagerFamilyInstances instances (the others are checked as each case runs, BuildCaseScenario). Also
// refuses a variant's planner option that no planner of the suite has. Sets plan_time_limit_s. The checks run
// on `jobs` threads; the error is the one the serial order meets first.
constexpr long kEagerFamilyInstances = 1000;
bool ValidateSuiteCases(Suite* suite, const Registry& registry, std::string* error, int jobs = 1);

}  // namespace vsplan
