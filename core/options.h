// String-keyed options for planners and controllers, with typed getters that report the offending key.
#pragma once

#include <map>
#include <string>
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

}  // namespace vsplan
