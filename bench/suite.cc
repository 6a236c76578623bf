#include "bench/suite.h"
#include "core/limits.h"
#include "core/log.h"
#include "core/text.h"
#include "core/yaml_util.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <functional>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

namespace vsplan {

namespace fs = std::filesystem;

namespace {

std::string Describe(const YAML::Node& n) { return DescribeYaml(n); }

std::string Item(const std::string& list, size_t i) { return list + "[" + std::to_string(i + 1) + "]"; }
std::string Join(const std::string& a, const std::string& b) { return JoinKey(a, b); }

// Labels go into case ids: keep [A-Za-z0-9_.+] and replace anything else by '_'.
std::string Sanitise(const std::string& s) {
  std::string o;
  for (char c : s) {
    const bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '+';
    o += ok ? c : '_';
  }
  return o.empty() ? "_" : o;
}

// The checks of the scenario files, for suite files: the first problem is kept as "KEY: problem".
using Reader = YamlReader;

// An override value as YAML flow text: 0.5, [0, 0, 0.6], {au: 700}.
std::string FlowText(const YAML::Node& n) {
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

bool ReadScenarios(const YAML::Node& list, const fs::path& base, Reader* rd, Suite* s) {
  std::uint64_t text_bytes = 0;  // the scenario files' texts read so far
  if (!rd->List(list, "scenarios")) return false;
  for (size_t i = 0; i < list.size(); ++i) {
    const YAML::Node it = list[i];
    const std::string key = Item("scenarios", i);
    SuiteScenario sc;
    if (!it.IsMap()) return rd->Fail(key, "expected a map {file: ...} or {family: ...}, got " + Describe(it));
    const bool has_file = it["file"].IsDefined(), has_family = it["family"].IsDefined();
    if (has_file == has_family) return rd->Fail(key, "give exactly one of file or family");
    if (has_file) {
      if (!rd->CheckKeys(it, key, {"file", "options"})) return false;
      if (it["options"].IsDefined()) {
        const std::string path = Join(key, "options");
        if (!rd->CheckKeys(it["options"], path, {}, true)) return false;
        for (const auto& kv : it["options"]) {
          if (!kv.second.IsScalar()) {
            return rd->Fail(Join(path, kv.first.Scalar()), "expected a scalar value, got " + Describe(kv.second));
          }
          sc.planner_options.Set(kv.first.Scalar(), kv.second.Scalar());
        }
      }
      std::string file;
      if (!rd->String(it["file"], Join(key, "file"), &file)) return false;
      if (file.empty()) return rd->Fail(Join(key, "file"), "must not be empty");
      const fs::path p = fs::path(file).is_absolute() ? fs::path(file) : base / file;
      sc.path = p.lexically_normal().string();
      std::string problem;
      if (!ReadInputFile(sc.path, InputKind::kScenario, &sc.text, &problem)) {  // its size cap before reading
        return rd->Fail(Join(key, "file"), "'" + sc.path + "': " + problem);
      }
      // Every item's text is kept (a file listed twice, twice): their sum is capped too.
      std::uint64_t total_cap = 0;
      if (!MaxSuiteScenarioTextBytes(&total_cap, &problem)) return rd->Fail(Join(key, "file"), problem);
      text_bytes += sc.text.size();
      if (text_bytes > total_cap) {
        return rd->Fail(Join(key, "file"), "the scenario files of the suite reach " + std::to_string(text_bytes) +
                                               " bytes with '" + sc.path + "', more than the " +
                                               std::to_string(total_cap / 1048576u) + " MiB allowed together (" +
                                               kMaxInputEnv + "=N raises it to N MiB)");
      }
      sc.label = Sanitise(fs::path(sc.path).stem().string());
    } else {
      if (!rd->CheckKeys(it, key, {}, /*allow_others=*/true)) return false;
      std::string family;
      if (!rd->String(it["family"], Join(key, "family"), &family)) return false;
      long long count = 0;
      if (!it["count"].IsDefined()) return rd->Fail(Join(key, "count"), "missing required key");
      if (!rd->Integer(it["count"], Join(key, "count"), 1, 100000000, &count)) return false;
      std::uint64_t seed = 1;
      if (it["seed"].IsDefined() && !rd->Unsigned64(it["seed"], Join(key, "seed"), &seed)) return false;
      std::vector<std::pair<std::string, std::string>> params;
      for (const auto& kv : it) {
        const std::string k = kv.first.Scalar();
        if (k == "family" || k == "count" || k == "seed") continue;
        if (!kv.second.IsScalar()) return rd->Fail(Join(key, k), "expected a number, got " + Describe(kv.second));
        params.emplace_back(k, kv.second.Scalar());
      }
      std::string problem;
      if (!MakeFamilyConfig(family, seed, static_cast<long>(count), params, &sc.family, &problem)) {
        return rd->FailWith(key + "." + problem);  // problem is "PARAMETER: ..."
      }
      sc.is_family = true;
      sc.label = family;
    }
    s->scenarios.push_back(sc);
  }
  return true;
}

// A grid (key -> values, in file order): its number of combinations, checked as the product grows (the product
// of many lists could wrap around); false with the message when above 100000.
using Grid = std::vector<std::pair<std::string, std::vector<std::string>>>;
bool GridCombinations(const Grid& grid, const std::string& key, Reader* rd, size_t* combos) {
  *combos = 1;
  for (const auto& g : grid) {
    *combos *= g.second.size();
    if (*combos > 100000) return rd->Fail(Join(key, "grid"), "more than 100000 combinations");
  }
  return true;
}

// Reads `grid: {key: [values]}` at `path` into *grid: key_ok checks each key (and fails with its message);
// values are scalars (planner options) or any YAML written back as flow text (scenario overrides).
bool ReadGrid(const YAML::Node& gr, const std::string& path, Reader* rd,
              const std::function<bool(const std::string&)>& key_ok, bool scalars_only, Grid* grid) {
  if (!rd->CheckKeys(gr, path, {}, true)) return false;
  for (const auto& kv : gr) {
    const std::string k = kv.first.Scalar();
    if (!key_ok(k)) return false;
    if (!rd->List(kv.second, Join(path, k))) return false;
    std::vector<std::string> values;
    for (size_t j = 0; j < kv.second.size(); ++j) {
      if (scalars_only && !kv.second[j].IsScalar()) {
        return rd->Fail(Join(path, k), "element " + std::to_string(j + 1) + ": expected a scalar value, got " +
                                           Describe(kv.second[j]));
      }
      values.push_back(scalars_only ? kv.second[j].Scalar() : FlowText(kv.second[j]));
    }
    grid->emplace_back(k, values);
  }
  return true;
}

// Combination c of a grid, the last key varying fastest: (key, value) in file order.
std::vector<std::pair<std::string, std::string>> GridCombination(const Grid& grid, size_t c) {
  std::vector<std::pair<std::string, std::string>> out(grid.size());
  for (size_t g = grid.size(); g-- > 0;) {
    const auto& values = grid[g].second;
    out[g] = {grid[g].first, values[c % values.size()]};
    c /= values.size();
  }
  return out;
}

bool ReadPlanners(const YAML::Node& list, const Registry& registry, Reader* rd, Suite* s) {
  if (!rd->List(list, "planners")) return false;
  for (size_t i = 0; i < list.size(); ++i) {
    const YAML::Node it = list[i];
    const std::string key = Item("planners", i);
    if (!rd->CheckKeys(it, key, {"name", "options", "grid"})) return false;
    std::string name;
    if (!it["name"].IsDefined()) return rd->Fail(Join(key, "name"), "missing required key");
    if (!rd->String(it["name"], Join(key, "name"), &name)) return false;
    const PlannerSpec* spec = registry.Find(name);
    if (spec == nullptr) {
      std::string known;
      for (const auto& n : registry.Names()) known += (known.empty() ? "" : ", ") + n;
      return rd->Fail(Join(key, "name"), "unknown planner '" + name + "' (registered: " + known + ")");
    }
    auto accepted = [&](const std::string& path, const std::string& k) {
      if (std::find(spec->option_keys.begin(), spec->option_keys.end(), k) != spec->option_keys.end()) return true;
      return rd->Fail(Join(path, k), spec->NoOption(k));
    };
    Options base;
    const YAML::Node opts = it["options"];
    if (opts.IsDefined()) {
      const std::string path = Join(key, "options");
      if (!rd->CheckKeys(opts, path, {}, true)) return false;
      for (const auto& kv : opts) {
        const std::string k = kv.first.Scalar();
        if (!accepted(path, k)) return false;
        if (!kv.second.IsScalar()) return rd->Fail(Join(path, k), "expected a scalar value, got " + Describe(kv.second));
        base.Set(k, kv.second.Scalar());
      }
    }
    // The grid: the cartesian product in file order, the last key varying fastest.
    Grid grid;
    const YAML::Node gr = it["grid"];
    if (gr.IsDefined()) {
      const std::string path = Join(key, "grid");
      const auto key_ok = [&](const std::string& k) {
        return accepted(path, k) && (!base.Has(k) || rd->Fail(Join(path, k), "also given in options"));
      };
      if (!ReadGrid(gr, path, rd, key_ok, /*scalars_only=*/true, &grid)) return false;
    }
    size_t combos = 1;
    if (!GridCombinations(grid, key, rd, &combos)) return false;
    for (size_t c = 0; c < combos; ++c) {
      SuitePlanner p;
      p.name = name;
      p.options = base;
      for (const auto& kv : GridCombination(grid, c)) p.options.Set(kv.first, kv.second);
      p.label = combos > 1 ? name + ".g" + std::to_string(c + 1) : name;
      p.item = static_cast<int>(i);
      std::string problem;
      if (!registry.Create(name, p.options, &problem)) {
        return rd->Fail(key, problem + (combos > 1 ? " (grid combination " + p.options.ToString() + ")" : ""));
      }
      s->planners.push_back(p);
    }
  }
  return true;
}

bool ReadVariants(const YAML::Node& list, Reader* rd, Suite* s) {
  if (!list.IsDefined()) {
    s->variants.push_back({"nominal", {}});
    return true;
  }
  if (!rd->List(list, "variants")) return false;
  std::set<std::string> names;
  for (size_t i = 0; i < list.size(); ++i) {
    const YAML::Node it = list[i];
    const std::string key = Item("variants", i);
    if (!rd->CheckKeys(it, key, {"name", "set", "grid"})) return false;
    SuiteVariant v;
    if (!it["name"].IsDefined()) return rd->Fail(Join(key, "name"), "missing required key");
    if (!rd->String(it["name"], Join(key, "name"), &v.name)) return false;
    if (v.name.empty() || Sanitise(v.name) != v.name) {
      return rd->Fail(Join(key, "name"), "expected a name of letters, digits, '_', '.' or '+', got '" + v.name + "'");
    }
    if (!names.insert(v.name).second) return rd->Fail(Join(key, "name"), "duplicate variant '" + v.name + "'");
    const YAML::Node set = it["set"];
    if (set.IsDefined()) {
      const std::string path = Join(key, "set");
      if (!rd->CheckKeys(set, path, {}, true)) return false;
      for (const auto& kv : set) {
        const std::string k = kv.first.Scalar();
        if (k.empty()) return rd->Fail(path, "empty key");
        v.overrides.push_back(k + "=" + FlowText(kv.second));
      }
    }
    // A grid of scenario keys: one variant per combination (the cartesian product in file order, the last key
    // varying fastest), named NAME.KEY1+V1.KEY2+V2 with each KEY's last segment (sanitised), after `set`.
    Grid grid;
    const YAML::Node gr = it["grid"];
    if (gr.IsDefined()) {
      const std::string path = Join(key, "grid");
      const auto key_ok = [&](const std::string& k) { return !k.empty() || rd->Fail(path, "empty key"); };
      if (!ReadGrid(gr, path, rd, key_ok, /*scalars_only=*/false, &grid)) return false;
    }
    size_t combos = 1;
    if (!GridCombinations(grid, key, rd, &combos)) return false;
    for (size_t c = 0; c < combos; ++c) {
      SuiteVariant g = v;
      std::string label = v.name;
      for (const auto& kv : GridCombination(grid, c)) {
        g.overrides.push_back(kv.first + "=" + kv.second);
        const size_t dot = kv.first.rfind('.');
        label += "." + kv.first.substr(dot == std::string::npos ? 0 : dot + 1) + "+" + kv.second;  // '=' is not a label character
      }
      if (!grid.empty()) g.name = Sanitise(label);
      if (!names.insert(g.name).second && !grid.empty()) {
        return rd->Fail(Join(key, "grid"), "two combinations make the same variant name '" + g.name + "'");
      }
      s->variants.push_back(g);
    }
  }
  return true;
}

}  // namespace

bool LoadSuiteFromString(const std::string& text, const std::string& path, const Registry& registry, Suite* suite,
                         std::string* error) {
  Suite s;
  s.path = path;
  s.text = text;
  s.name = fs::path(path).stem().string();
  Reader rd;
  bool ok = false;
  try {
    // Depth and scalar sizes on the parser's events, before yaml-cpp builds a tree (core/limits.h).
    const std::string bound = YamlBoundsProblem(text);
    if (!bound.empty()) {
      if (error) *error = OneLineMessage(path + ": " + bound);
      return false;
    }
    const YAML::Node root = YAML::Load(text);
    const fs::path base = fs::path(path).parent_path();
    ok = rd.CheckKeys(root, "", {"name", "description", "seed", "repetitions", "time_s", "max_iterations", "scenarios",
                                 "planners", "variants"});
    if (ok && root["name"].IsDefined()) {
      ok = rd.String(root["name"], "name", &s.name) && (!s.name.empty() || rd.Fail("name", "must not be empty"));
    }
    if (ok && root["description"].IsDefined()) ok = rd.String(root["description"], "description", &s.description);
    if (ok && root["seed"].IsDefined()) {
      ok = rd.Unsigned64(root["seed"], "seed", &s.seed);
      s.has_seed = true;
    }
    if (ok && root["repetitions"].IsDefined()) {
      long long r = 1;
      ok = rd.Integer(root["repetitions"], "repetitions", 1, 1000000, &r);
      s.repetitions = static_cast<int>(r);
    }
    // One budget for every planner of the suite: planner.max_time_s (time_s) and / or planner.max_iterations.
    if (ok && root["time_s"].IsDefined()) {
      ok = rd.Number(root["time_s"], "time_s", &s.time_s) &&
           ((s.time_s > 0.0 && s.time_s <= 1e6) ||
            rd.Fail("time_s", "must be in (0, 1e6] s, got " + std::to_string(s.time_s)));
    }
    if (ok && root["max_iterations"].IsDefined()) {
      long long it = 0;
      ok = rd.Integer(root["max_iterations"], "max_iterations", 1, 1000000000000LL, &it);
      s.max_iterations = static_cast<long>(it);
    }
    if (ok && !root["scenarios"].IsDefined()) ok = rd.Fail("scenarios", "missing required key");
    if (ok) ok = ReadScenarios(root["scenarios"], base, &rd, &s);
    if (ok && !root["planners"].IsDefined()) ok = rd.Fail("planners", "missing required key");
    if (ok) ok = ReadPlanners(root["planners"], registry, &rd, &s);
    if (ok) ok = ReadVariants(root["variants"], &rd, &s);
    for (size_t i = 0; ok && i < s.scenarios.size(); ++i) {  // a scenario's option no planner has is a typo
      for (const auto& kv : s.scenarios[i].planner_options.values()) {
        bool used = false;
        for (const SuitePlanner& p : s.planners) {
          const PlannerSpec* spec = registry.Find(p.name);
          used = used || (spec != nullptr && std::find(spec->option_keys.begin(), spec->option_keys.end(), kv.first) !=
                                                 spec->option_keys.end());
        }
        if (!used) {
          ok = rd.Fail(Join(Join(Item("scenarios", i), "options"), kv.first), "no planner of the suite has this option");
          break;
        }
      }
    }
    if (ok) {
      // The number of cases, in doubles (CaseCount's long product could overflow): at most kMaxSuiteCases.
      double instances = 0.0;
      for (const auto& sc : s.scenarios) instances += static_cast<double>(sc.instances());
      const double cases = instances * static_cast<double>(s.planners.size()) *
                           static_cast<double>(s.variants.size()) * static_cast<double>(s.repetitions);
      if (cases > static_cast<double>(kMaxSuiteCases)) {
        std::ostringstream os;
        os << "the suite expands to " << cases << " cases (" << instances << " scenario instances x "
           << s.planners.size() << " planner configurations x " << s.variants.size() << " variants x "
           << s.repetitions << " repetitions), more than the " << kMaxSuiteCases << " allowed";
        ok = rd.Fail("(top level)", os.str());
      }
    }
  } catch (const YAML::Exception& e) {
    ok = false;
    if (error) *error = OneLineMessage(path + ": " + YamlErrorText(e));
    return false;
  } catch (const std::exception& e) {
    ok = false;
    rd.Fail("(top level)", std::string("internal error while reading the suite: ") + e.what());
  }
  if (!ok) {
    if (error) *error = OneLineMessage(path + ": " + (rd.error().empty() ? "invalid suite" : rd.error()));
    return false;
  }
  *suite = s;
  return true;
}

bool LoadSuite(const std::string& path, const Registry& registry, Suite* suite, std::string* error) {
  std::string text, problem;
  if (!ReadInputFile(path, InputKind::kSuite, &text, &problem)) {  // the size cap before a byte is read
    *error = OneLineMessage(path + ": " + problem);
    return false;
  }
  return LoadSuiteFromString(text, path, registry, suite, error);
}

namespace {
long PerInstance(const Suite& s) {
  return static_cast<long>(s.planners.size()) * static_cast<long>(s.variants.size()) * s.repetitions;
}
}  // namespace

long CaseCount(const Suite& suite) {
  long n = 0;
  for (const auto& sc : suite.scenarios) n += sc.instances();
  return n * PerInstance(suite);
}

BenchCase CaseAt(const Suite& suite, long index) {
  BenchCase c;
  c.index = index;
  const long per = PerInstance(suite);
  long instance_global = index / per, rest = index % per;
  for (size_t i = 0; i < suite.scenarios.size(); ++i) {
    const long n = suite.scenarios[i].instances();
    if (instance_global < n) {
      c.item = static_cast<int>(i);
      c.instance = instance_global;
      break;
    }
    instance_global -= n;
  }
  c.repetition = static_cast<int>(rest % suite.repetitions);
  rest /= suite.repetitions;
  c.variant = static_cast<int>(rest % static_cast<long>(suite.variants.size()));
  c.planner = static_cast<int>(rest / static_cast<long>(suite.variants.size()));
  return c;
}

long ExecutionIndex(const Suite& suite, long k) {
  const long per = PerInstance(suite);
  const long planners = static_cast<long>(suite.planners.size());
  if (per <= 0 || planners <= 1) return k;
  const long instance = k / per, rest = k % per;
  const long inner = per / planners;  // the variants x repetitions of one planner configuration
  const long slot = rest / inner, within = rest % inner;
  // The slot-th element of this instance's shuffled configurations (Fisher-Yates from the back, each swap drawn
  // from the instance and the position): O(planners) per case.
  std::vector<long> order(static_cast<size_t>(planners));
  for (long j = 0; j < planners; ++j) order[static_cast<size_t>(j)] = j;
  for (long j = planners - 1; j > 0; --j) {
    const std::uint64_t draw = SeedMix(static_cast<std::uint64_t>(instance), static_cast<std::uint64_t>(j));
    const long pick = static_cast<long>(draw % static_cast<std::uint64_t>(j + 1));
    std::swap(order[static_cast<size_t>(j)], order[static_cast<size_t>(pick)]);
  }
  return instance * per + order[static_cast<size_t>(slot)] * inner + within;
}

std::string CaseId(const Suite& suite, const BenchCase& c) {
  const long total = CaseCount(suite);
  int width = 6;
  for (long t = 1000000; t <= total - 1 && width < 18; t *= 10) ++width;
  std::string idx = std::to_string(c.index);
  if (static_cast<int>(idx.size()) < width) idx.insert(0, static_cast<size_t>(width) - idx.size(), '0');
  const SuiteScenario& sc = suite.scenarios[static_cast<size_t>(c.item)];
  const std::string scen = sc.is_family ? sc.label + "_s" + std::to_string(sc.family.seed) + "_i" +
                                              std::to_string(c.instance)
                                        : sc.label;
  return idx + "-" + scen + "-" + suite.planners[static_cast<size_t>(c.planner)].label + "-" +
         suite.variants[static_cast<size_t>(c.variant)].name + "-r" + std::to_string(c.repetition);
}

long CaseIndexFromId(const std::string& id) {
  size_t i = 0;
  long v = 0;
  while (i < id.size() && std::isdigit(static_cast<unsigned char>(id[i])) && i < 18) v = v * 10 + (id[i++] - '0');
  if (i == 0 || i >= id.size() || id[i] != '-') return -1;
  return v;
}

namespace {

bool LoadInstance(const Suite& suite, int item, long instance, int variant, Scenario* sc, std::string* error) {
  const SuiteScenario& s = suite.scenarios[static_cast<size_t>(item)];
  const SuiteVariant& v = suite.variants[static_cast<size_t>(variant)];
  std::string text = s.text, source = s.path, problem;
  if (s.is_family && v.overrides.empty()) {
    // The case built directly (the Scenario its text loads as, bench/generate.h): no text written and parsed.
    source = GeneratedCaseName(s.family, instance) + ".yaml";
    bool refused = false;
    if (!GenerateCaseScenario(s.family, instance, source, sc, &problem, &refused)) {
      *error = suite.path + ": " + Item("scenarios", static_cast<size_t>(item)) +
               (refused ? " with variant '" + v.name + "'" : std::string()) + ": " + problem;
      return false;
    }
    return true;
  }
  if (s.is_family) {
    if (!GenerateCaseYaml(s.family, instance, &text, &problem)) {
      *error = suite.path + ": " + Item("scenarios", static_cast<size_t>(item)) + ": " + problem;
      return false;
    }
    source = GeneratedCaseName(s.family, instance) + ".yaml";
  }
  if (!LoadScenarioFromString(text, source, v.overrides, sc, &problem)) {
    *error = suite.path + ": " + Item("scenarios", static_cast<size_t>(item)) + " with variant '" + v.name +
             "': " + problem;
    return false;
  }
  return true;
}

void ApplyPlanner(const Suite& suite, const BenchCase& c, const Registry& registry, Scenario* sc) {
  const CaseSeeds seeds = CaseSeedsOf(suite, c, sc->noise.seed);
  sc->noise.seed = seeds.noise;
  if (suite.time_s > 0.0) sc->plan_max_time_s = suite.time_s;
  if (suite.max_iterations > 0) sc->plan_max_iterations = suite.max_iterations;
  const SuitePlanner& p = suite.planners[static_cast<size_t>(c.planner)];
  if (sc->planner != p.name) {
    // The scenario's options (its file's or a variant's) that the suite's planner does not have are dropped,
    // and reported in the run's unused_keys.
    const Options kept = registry.AcceptedOptions(p.name, sc->planner_options);
    for (const auto& kv : sc->planner_options.values()) {
      if (!kept.Has(kv.first)) sc->unused_keys.push_back("planner.options." + kv.first);
    }
    sc->planner_options = kept;
    sc->planner = p.name;
  }
  // A randomised planner (one with a `seed` option: the OMPL family) draws from the case's own stream, so that
  // repetitions are independent runs; a seed the suite's planner item sets itself is kept.
  const PlannerSpec* spec = registry.Find(p.name);
  if (spec != nullptr && !p.options.Has("seed") &&
      std::find(spec->option_keys.begin(), spec->option_keys.end(), "seed") != spec->option_keys.end()) {
    sc->planner_options.Set("seed", std::to_string(seeds.planner));
  }
  const Options scenario_options = registry.AcceptedOptions(p.name, suite.scenarios[static_cast<size_t>(c.item)].planner_options);
  for (const auto& kv : scenario_options.values()) sc->planner_options.Set(kv.first, kv.second);
  for (const auto& kv : p.options.values()) sc->planner_options.Set(kv.first, kv.second);
}

}  // namespace

std::uint64_t SeedMix(std::uint64_t h, std::uint64_t x) {
  // SplitMix64's finaliser of (h combined with x): every bit of both inputs moves every bit of the result.
  std::uint64_t z = h ^ (x + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2));
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

std::uint64_t SeedOfText(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a, 64 bits
  for (unsigned char ch : s) {
    h ^= ch;
    h *= 1099511628211ull;
  }
  return h;
}

CaseSeeds CaseSeedsOf(const Suite& suite, const BenchCase& c, std::uint64_t scenario_noise_seed) {
  const std::uint64_t base = suite.has_seed ? suite.seed : scenario_noise_seed;
  const SuiteScenario& item = suite.scenarios[static_cast<size_t>(c.item)];
  std::uint64_t h = SeedMix(base, SeedOfText(item.label));
  h = SeedMix(h, static_cast<std::uint64_t>(c.instance));
  h = SeedMix(h, SeedOfText(suite.variants[static_cast<size_t>(c.variant)].name));
  h = SeedMix(h, static_cast<std::uint64_t>(c.repetition));
  CaseSeeds s;
  s.noise = h;
  s.case_seed = SeedMix(h, SeedOfText(suite.planners[static_cast<size_t>(c.planner)].label));
  s.planner = 1 + static_cast<int>(s.case_seed % 2147483646ull);  // OMPL's seeds are 32-bit and >= 1
  return s;
}

bool BuildCaseScenario(const Suite& suite, const BenchCase& c, const Registry& registry, Scenario* sc,
                       std::string* error, CaseSeeds* seeds) {
  if (!LoadInstance(suite, c.item, c.instance, c.variant, sc, error)) {
    *error = OneLineMessage(*error);
    return false;
  }
  if (seeds != nullptr) *seeds = CaseSeedsOf(suite, c, sc->noise.seed);
  ApplyPlanner(suite, c, registry, sc);
  return true;
}

namespace {

// Checks one (scenario instance, variant): it loads, a planner option it sets belongs to some planner of the
// suite, every planner of the suite is built on it. *limit_s: its planner.max_time_s. *warnings: the plausibility
// warnings of a file item (Scenario::warnings), as "SUITE: scenarios[I] (FILE) with variant 'V': KEY: message".
bool ValidateInstance(const Suite& suite, const Registry& registry, size_t item, long inst, size_t v,
                      double* limit_s, std::string* error, std::vector<std::string>* warnings) {
  Scenario loaded;
  if (!LoadInstance(suite, static_cast<int>(item), inst, static_cast<int>(v), &loaded, error)) {
    *error = OneLineMessage(*error);
    return false;
  }
  *limit_s = loaded.plan_max_time_s;
  if (!suite.scenarios[item].is_family) {
    for (const std::string& w : loaded.warnings) {
      warnings->push_back(OneLineMessage(suite.path + ": " + Item("scenarios", item) + " (" + suite.scenarios[item].path +
                                         ") with variant '" + suite.variants[v].name + "': " + w));
    }
  }
  // A planner option that a variant sets and no planner of the suite has is a typo, not a carried key.
  for (const std::string& k : loaded.planner_options_set) {
    bool used = false;
    for (const SuitePlanner& p : suite.planners) {
      const PlannerSpec* spec = registry.Find(p.name);
      used = used || (spec != nullptr && std::find(spec->option_keys.begin(), spec->option_keys.end(), k) !=
                                             spec->option_keys.end());
    }
    if (!used) {
      *error = OneLineMessage(suite.path + ": " + Item("variants", v) + ".set: planner.options." + k +
                              ": no planner of the suite has this option");
      return false;
    }
  }
  for (size_t p = 0; p < suite.planners.size(); ++p) {
    BenchCase c;
    c.item = static_cast<int>(item);
    c.instance = inst;
    c.variant = static_cast<int>(v);
    c.planner = static_cast<int>(p);
    Scenario sc = loaded;
    ApplyPlanner(suite, c, registry, &sc);
    std::string problem;
    if (!registry.Create(sc.planner, sc.planner_options, &problem)) {
      *error = OneLineMessage(suite.path + ": " + Item("planners", static_cast<size_t>(suite.planners[p].item)) +
                              " on " + Item("scenarios", item) + " (" + sc.name + ") with variant '" +
                              suite.variants[v].name + "': " + problem);
      return false;
    }
  }
  return true;
}

}  // namespace

bool ValidateSuiteCases(Suite* suite, const Registry& registry, std::string* error, int jobs) {
  // A generated family is checked here for its first kEagerFamilyInstances instances, the others as each
  // case runs (BuildCaseScenario, then the planner built by RunScenario): a family of 1e8 cases does not
  // wait hours before its first run. plan_time_limit_s is exact all the same: a generated text never sets
  // planner.max_time_s, so it depends on the variant only.
  // The checks, (item, instance, variant) in suite order, numbered 0..n-1: `jobs` threads take them in turn;
  // the error reported is the one of the lowest number, whatever the threads' timing (the serial message).
  std::vector<std::pair<size_t, long>> items;  // (item, instances checked)
  long n = 0;
  for (size_t item = 0; item < suite->scenarios.size(); ++item) {
    const long checked = std::min<long>(suite->scenarios[item].instances(), kEagerFamilyInstances);
    items.emplace_back(item, checked);
    n += checked * static_cast<long>(suite->variants.size());
  }
  const long n_variants = static_cast<long>(suite->variants.size());
  std::atomic<long> next{0}, first_bad{n};
  std::vector<std::vector<std::string>> warnings(static_cast<size_t>(n));  // by check, written in that order
  std::mutex mu;
  std::string bad_error;
  double limit = 0.0;
  auto work = [&]() {
    double my_limit = 0.0;
    for (long k = next.fetch_add(1); k < first_bad.load(); k = next.fetch_add(1)) {
      long rest = k;
      size_t i = 0;
      while (rest >= items[i].second * n_variants) rest -= items[i++].second * n_variants;
      double l = 0.0;
      std::string e;
      if (!ValidateInstance(*suite, registry, items[i].first, rest / n_variants, static_cast<size_t>(rest % n_variants),
                            &l, &e, &warnings[static_cast<size_t>(k)])) {
        std::lock_guard<std::mutex> lock(mu);
        if (k < first_bad.load()) {
          first_bad = k;
          bad_error = e;
        }
        break;
      }
      my_limit = std::max(my_limit, l);
    }
    std::lock_guard<std::mutex> lock(mu);
    limit = std::max(limit, my_limit);
  };
  const long threads = std::max<long>(1, std::min<long>(jobs, n));
  std::vector<std::thread> pool;
  for (long t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (first_bad.load() < n) {
    *error = bad_error;
    return false;
  }
  for (const auto& ws : warnings) {
    for (const std::string& w : ws) LogWarn(w);
  }
  suite->plan_time_limit_s = suite->time_s > 0.0 ? suite->time_s : limit;
  return true;
}

}  // namespace vsplan
