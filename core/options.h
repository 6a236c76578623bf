// String-keyed options for planners and controllers, with typed getters that report the offending key.
#pragma once

#include <functional>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace vsplan {

class Options {
 public:
  Options() = default;
  explicit Options(std::map<std::string, std::string> values) : values_(std::move(values)) {}

  void Set(const std::string& key, const std::string& value) { values_[key] = value; }
  bool Has(const std::string& key) const { return values_.count(key) != 0; }
  const std::map<std::string, std::string>& values() const { return values_; }

  // Each getter returns `fallback` when the key is absent; when it is present but does not parse (or is not
  // finite), it returns false and writes "option 'key': expected a number, got 'abc'" into *error.
  bool GetDouble(const std::string& key, double fallback, double* out, std::string* error) const;
  bool GetInt(const std::string& key, int fallback, int* out, std::string* error) const;
  bool GetBool(const std::string& key, bool fallback, bool* out, std::string* error) const;
  bool GetString(const std::string& key, const std::string& fallback, std::string* out) const;

  // Keys not listed in `known`, for a clear "unknown option" message.
  std::vector<std::string> UnknownKeys(const std::vector<std::string>& known) const;
  // "k1=v1;k2=v2" in key order: the `options` column of the benchmark tables.
  std::string ToString() const;

 private:
  std::map<std::string, std::string> values_;
};


// ---------------------------------------------------------------------------------------------------------
// Options declared once: a planner's options struct S (fields with in-class defaults) is described by an
// OptionTable<S>, one row per key (name, field, bound, unit, one-line help). The key list, the parser, the
// validation message, `vsplan list planners --verbose` and the docs test (tests/options_test.cc) all come from
// the rows; the defaults come from the default-constructed S. Adding an option is one field, one row, one row
// of its docs table, and its use.

// The admissible values of a numeric option: lo <= v (lo < v when lo_open) and v <= hi (v < hi when hi_open);
// an infinite end is no bound. Every value must also be finite.
struct Bound {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;

  static Bound Any() { return Bound{}; }
  static Bound AtLeast(double lo) { return Bound{lo, std::numeric_limits<double>::infinity(), false, false}; }
  static Bound Above(double lo) { return Bound{lo, std::numeric_limits<double>::infinity(), true, false}; }
  // in [lo, hi], in (lo, hi), in [lo, hi) ... as the flags say
  static Bound In(double lo, double hi, bool lo_open, bool hi_open) { return Bound{lo, hi, lo_open, hi_open}; }

  bool Holds(double v) const;
  std::string Text() const;  // ">= 0", "> 0", "in (0, 0.5)", "in [2, 40]", "finite"
};

// What `vsplan list planners --verbose` and the docs test show of one option.
struct OptionInfo {
  std::string key;
  std::string default_value;  // as text, taken from the default-constructed options struct
  std::string unit;           // "px", "s", "" when the value has none
  std::string allowed;        // "> 0", "in [0, 1)", "length or energy", "true or false"
  std::string help;           // one line
};

// A number as the tables and messages write it: the shortest text that reads back to the same double
// (0.005, 1e-06 as 1e-6, 20).
std::string OptionNumber(double v);
// "a, b or c"
std::string OptionChoices(const std::vector<std::string>& names);

template <typename S>
class OptionTable {
 public:
  OptionTable& Real(std::string key, double S::*field, Bound bound, std::string unit, std::string help) {
    Row r{{key, "", std::move(unit), bound.Text(), std::move(help)}, {}, {}, {}};
    r.read = [key, field](const Options& o, S* s, std::string* e) { return o.GetDouble(key, s->*field, &(s->*field), e); };
    r.check = [key, field, bound](const S& s, std::string* e) { return CheckNumber(key, s.*field, bound, e); };
    r.show = [field](const S& s) { return OptionNumber(s.*field); };
    return Push(std::move(r));
  }
  OptionTable& Integer(std::string key, int S::*field, Bound bound, std::string unit, std::string help) {
    Row r{{key, "", std::move(unit), bound.Text(), std::move(help)}, {}, {}, {}};
    r.read = [key, field](const Options& o, S* s, std::string* e) { return o.GetInt(key, s->*field, &(s->*field), e); };
    r.check = [key, field, bound](const S& s, std::string* e) { return CheckNumber(key, s.*field, bound, e); };
    r.show = [field](const S& s) { return std::to_string(s.*field); };
    return Push(std::move(r));
  }
  OptionTable& Flag(std::string key, bool S::*field, std::string help) {
    Row r{{key, "", "", "true or false", std::move(help)}, {}, {}, {}};
    r.read = [key, field](const Options& o, S* s, std::string* e) { return o.GetBool(key, s->*field, &(s->*field), e); };
    r.check = [](const S&, std::string*) { return true; };
    r.show = [field](const S& s) { return std::string(s.*field ? "true" : "false"); };
    return Push(std::move(r));
  }
  // A value named by one of `choices` (an enum, or a string field restricted to a few words).
  template <typename E>
  OptionTable& Choice(std::string key, E S::*field, std::vector<std::pair<std::string, E>> choices, std::string help) {
    std::vector<std::string> names;
    for (const auto& c : choices) names.push_back(c.first);
    const std::string allowed = OptionChoices(names);
    Row r{{key, "", "", allowed, std::move(help)}, {}, {}, {}};
    r.read = [key, field, choices, allowed](const Options& o, S* s, std::string* e) {
      if (!o.Has(key)) return true;
      std::string text;
      o.GetString(key, "", &text);
      for (const auto& c : choices) {
        if (c.first == text) {
          s->*field = c.second;
          return true;
        }
      }
      if (e) *e = "option '" + key + "': expected " + allowed + ", got '" + text + "'";
      return false;
    };
    r.check = [key, field, choices, allowed](const S& s, std::string* e) {
      for (const auto& c : choices) {
        if (c.second == s.*field) return true;
      }
      if (e) *e = "option '" + key + "': expected " + allowed;
      return false;
    };
    r.show = [field, choices](const S& s) {
      for (const auto& c : choices) {
        if (c.second == s.*field) return c.first;
      }
      return std::string("?");
    };
    return Push(std::move(r));
  }
  // A key that this family no longer accepts, with the reason (one line, naming what to use instead). Not
  // listed among the keys; Read refuses it with the reason.
  OptionTable& Retired(std::string key, std::string reason) {
    retired_.emplace_back(std::move(key), std::move(reason));
    return *this;
  }

  // The keys, in row order, leaving out `without`.
  std::vector<std::string> Keys(const std::vector<std::string>& without = {}) const {
    std::vector<std::string> k;
    for (const auto& r : rows_) {
      if (!Contains(without, r.info.key)) k.push_back(r.info.key);
    }
    return k;
  }
  std::vector<OptionInfo> Info(const std::vector<std::string>& without = {}) const {
    const S defaults{};
    std::vector<OptionInfo> out;
    for (const auto& r : rows_) {
      if (Contains(without, r.info.key)) continue;
      out.push_back(r.info);
      out.back().default_value = r.show(defaults);
    }
    return out;
  }
  // Every row's key and value as `vsplan list planners --verbose` shows it (so that two structs compare by
  // their option values).
  std::vector<std::pair<std::string, std::string>> Values(const S& s) const {
    std::vector<std::pair<std::string, std::string>> v;
    for (const auto& r : rows_) v.emplace_back(r.info.key, r.show(s));
    return v;
  }
  // Every row's bound holds; else false with "KEY must be >= 0, got -1" in *error (the first row that fails).
  bool Check(const S& s, std::string* error) const {
    for (const auto& r : rows_) {
      if (!r.check(s, error)) return false;
    }
    return true;
  }
  // The values given in `o` over *out (keys absent keep *out's values), then Check. *out is written only on
  // success. Unknown keys are the registry's business (Registry::Create), retired ones are refused here.
  bool Read(const Options& o, S* out, std::string* error) const {
    for (const auto& kv : retired_) {
      if (o.Has(kv.first)) {
        if (error) *error = "option '" + kv.first + "': " + kv.second;
        return false;
      }
    }
    S s = *out;
    for (const auto& r : rows_) {
      if (!r.read(o, &s, error)) return false;
    }
    if (!Check(s, error)) return false;
    *out = s;
    return true;
  }
  const std::vector<std::pair<std::string, std::string>>& retired() const { return retired_; }

 private:
  struct Row {
    OptionInfo info;
    std::function<bool(const Options&, S*, std::string*)> read;
    std::function<bool(const S&, std::string*)> check;
    std::function<std::string(const S&)> show;
  };
  OptionTable& Push(Row r) {
    rows_.push_back(std::move(r));
    return *this;
  }
  static bool Contains(const std::vector<std::string>& v, const std::string& k) {
    for (const auto& x : v) {
      if (x == k) return true;
    }
    return false;
  }
  static bool CheckNumber(const std::string& key, double v, const Bound& b, std::string* error) {
    if (b.Holds(v)) return true;
    if (error) *error = key + " must be " + b.Text() + ", got " + OptionNumber(v);
    return false;
  }
  std::vector<Row> rows_;
  std::vector<std::pair<std::string, std::string>> retired_;
};

}  // namespace vsplan
