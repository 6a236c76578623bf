// Options declared once (core/options.h, OptionTable): the rows make the keys, the parser, the validation
// message and the documentation; the docs tables agree with them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "core/options.h"
#include "core/planner.h"

namespace vsplan {
namespace {

enum class Colour { kRed, kBlue };

struct Demo {
  double rate_hz = 2.5;
  int count = 3;
  bool on = true;
  Colour colour = Colour::kBlue;
  static const OptionTable<Demo>& Table() {
    static const OptionTable<Demo> t = OptionTable<Demo>()
                                           .Real("rate_hz", &Demo::rate_hz, Bound::Above(0), "Hz", "a rate")
                                           .Integer("count", &Demo::count, Bound::In(1, 10, false, false), "", "a count")
                                           .Flag("on", &Demo::on, "a switch")
                                           .Choice("colour", &Demo::colour, {{"red", Colour::kRed}, {"blue", Colour::kBlue}},
                                                   "a colour")
                                           .Retired("speed", "renamed rate_hz");
    return t;
  }
};

TEST(OptionTable, KeysAndDefaultsComeFromTheRowsAndTheDefaultStruct) {
  EXPECT_EQ(Demo::Table().Keys(), (std::vector<std::string>{"rate_hz", "count", "on", "colour"}));
  EXPECT_EQ(Demo::Table().Keys({"on"}), (std::vector<std::string>{"rate_hz", "count", "colour"}));
  const auto info = Demo::Table().Info();
  ASSERT_EQ(info.size(), 4u);
  EXPECT_EQ(info[0].default_value, "2.5");
  EXPECT_EQ(info[0].unit, "Hz");
  EXPECT_EQ(info[0].allowed, "> 0");
  EXPECT_EQ(info[1].allowed, "in [1, 10]");
  EXPECT_EQ(info[2].default_value, "true");
  EXPECT_EQ(info[3].default_value, "blue");
  EXPECT_EQ(info[3].allowed, "red or blue");
}

Options One(const std::string& key, const std::string& value) {
  Options o;
  o.Set(key, value);
  return o;
}

TEST(OptionTable, ReadParsesChecksAndNamesTheKey) {
  Demo d;
  std::string e;
  ASSERT_TRUE(Demo::Table().Read(Options(std::map<std::string, std::string>{{"rate_hz", "4"}, {"colour", "red"}, {"on", "false"}}), &d, &e)) << e;
  EXPECT_EQ(d.rate_hz, 4.0);
  EXPECT_EQ(d.colour, Colour::kRed);
  EXPECT_FALSE(d.on);
  EXPECT_EQ(d.count, 3);  // absent: kept

  Demo untouched;
  EXPECT_FALSE(Demo::Table().Read(One("count", "11"), &untouched, &e));
  EXPECT_EQ(e, "count must be in [1, 10], got 11");
  EXPECT_EQ(untouched.count, 3);  // written only on success
  EXPECT_FALSE(Demo::Table().Read(One("rate_hz", "0"), &untouched, &e));
  EXPECT_EQ(e, "rate_hz must be > 0, got 0");
  EXPECT_FALSE(Demo::Table().Read(One("colour", "green"), &untouched, &e));
  EXPECT_EQ(e, "option 'colour': expected red or blue, got 'green'");
  EXPECT_FALSE(Demo::Table().Read(One("rate_hz", "fast"), &untouched, &e));
  EXPECT_NE(e.find("option 'rate_hz'"), std::string::npos) << e;
  EXPECT_FALSE(Demo::Table().Read(One("speed", "1"), &untouched, &e));
  EXPECT_EQ(e, "option 'speed': renamed rate_hz");
}

TEST(OptionTable, CheckRefusesANonFiniteValueSetInCode) {
  Demo d;
  std::string e;
  EXPECT_TRUE(Demo::Table().Check(d, &e));
  d.rate_hz = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(Demo::Table().Check(d, &e));
  EXPECT_EQ(e, "rate_hz must be > 0, got inf");
}

TEST(OptionNumber, ShortestTextThatReadsBack) {
  EXPECT_EQ(OptionNumber(20.0), "20");
  EXPECT_EQ(OptionNumber(40.0), "40");
  EXPECT_EQ(OptionNumber(0.005), "0.005");
  EXPECT_EQ(OptionNumber(1e-6), "1e-6");
  EXPECT_EQ(OptionNumber(0.1), "0.1");
  EXPECT_EQ(OptionNumber(2000.0), "2000");
}

TEST(PlannerOptions, EveryBuiltinPlannerHasATableAndValidDefaults) {
  const Registry& r = BuiltinRegistry();
  for (const std::string& name : r.Names()) {
    const PlannerSpec* s = r.Find(name);
    ASSERT_EQ(s->options.size(), s->option_keys.size()) << name << ": keys without a table row";
    std::string e;
    EXPECT_NE(r.Create(name, Options{}, &e), nullptr) << name << ": " << e;
  }
}

// The options tables of the docs: "<!-- options of: NAME ... -->" followed by a markdown table whose rows start
// with "| `key` | default |".
struct DocTable {
  std::string file;
  std::vector<std::string> planners;
  std::map<std::string, std::string> defaults;  // key -> default as written
};

std::vector<DocTable> ReadDocTables(const std::string& file) {
  std::ifstream in(std::string(VSPLAN_SOURCE_DIR) + "/" + file);
  EXPECT_TRUE(in.good()) << file;
  std::vector<DocTable> tables;
  const std::regex marker(R"(^<!-- options of: ([a-z0-9_ ]+) -->$)");
  const std::regex row(R"(^\| `([a-z0-9_]+)` \| ([^|]*) \|)");
  std::string line;
  bool in_table = false;
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_match(line, m, marker)) {
      DocTable t;
      t.file = file;
      std::istringstream names(m[1].str());
      for (std::string n; names >> n;) t.planners.push_back(n);
      tables.push_back(t);
      in_table = true;
      continue;
    }
    if (!in_table) continue;
    if (line.empty() && !tables.back().defaults.empty()) {
      in_table = false;
      continue;
    }
    if (std::regex_search(line, m, row)) {
      std::string d = m[2].str();
      d.erase(std::remove(d.begin(), d.end(), '`'), d.end());
      while (!d.empty() && d.back() == ' ') d.pop_back();
      EXPECT_TRUE(tables.back().defaults.emplace(m[1].str(), d).second) << file << ": key " << m[1] << " twice";
    }
  }
  return tables;
}

bool SameDefault(const std::string& doc, const std::string& code) {
  if (doc == code) return true;
  char* end_a = nullptr;
  char* end_b = nullptr;
  const double a = std::strtod(doc.c_str(), &end_a), b = std::strtod(code.c_str(), &end_b);
  return !doc.empty() && !code.empty() && *end_a == '\0' && *end_b == '\0' && a == b;
}

TEST(PlannerOptions, DocsListExactlyTheKeysOfEachPlannerWithTheirDefaults) {
  const Registry& r = BuiltinRegistry();
  std::set<std::string> documented;
  for (const char* file : {"docs/potential_field.md", "docs/planner_options.md"}) {
    for (const DocTable& t : ReadDocTables(file)) {
      std::set<std::string> keys;
      for (const std::string& name : t.planners) {
        const PlannerSpec* s = r.Find(name);
        ASSERT_NE(s, nullptr) << t.file << ": documents unknown planner " << name;
        documented.insert(name);
        for (const OptionInfo& o : s->options) {
          keys.insert(o.key);
          const auto d = t.defaults.find(o.key);
          if (d == t.defaults.end()) {
            ADD_FAILURE() << t.file << ": " << name << " has option " << o.key << ", not in its docs table";
          } else {
            EXPECT_TRUE(SameDefault(d->second, o.default_value))
                << t.file << ": " << name << "." << o.key << " documented default " << d->second << ", code "
                << o.default_value;
          }
        }
      }
      for (const auto& kv : t.defaults) {
        EXPECT_TRUE(keys.count(kv.first) > 0) << t.file << ": documents " << kv.first << ", which no planner of the "
                                              << "table has";
      }
    }
  }
  for (const std::string& name : r.Names()) {
    EXPECT_TRUE(documented.count(name) > 0) << name << ": its options are documented in no docs table";
  }
}

}  // namespace
}  // namespace vsplan
