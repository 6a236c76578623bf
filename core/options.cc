#include "core/options.h"

#include "core/text.h"

#include <algorithm>

namespace vsplan {

bool Options::GetDouble(const std::string& key, double fallback, double* out, std::string* error) const {
  auto it = values_.find(key);
  if (it == values_.end()) {
    *out = fallback;
    return true;
  }
  double v = 0.0;
  std::string problem;
  if (!ParseDecimal(it->second, &v, &problem)) {
    if (error) *error = "option '" + key + "': " + problem;
    return false;
  }
  *out = v;
  return true;
}

bool Options::GetInt(const std::string& key, int fallback, int* out, std::string* error) const {
  auto it = values_.find(key);
  if (it == values_.end()) {
    *out = fallback;
    return true;
  }
  long long v = 0;
  std::string problem;
  if (!ParseDecimalInteger(it->second, -2147483647LL, 2147483647LL, &v, &problem)) {
    if (error) *error = "option '" + key + "': " + problem;
    return false;
  }
  *out = static_cast<int>(v);
  return true;
}

bool Options::GetBool(const std::string& key, bool fallback, bool* out, std::string* error) const {
  auto it = values_.find(key);
  if (it == values_.end()) {
    *out = fallback;
    return true;
  }
  const std::string& s = it->second;
  if (s == "true" || s == "1" || s == "yes" || s == "on") {
    *out = true;
  } else if (s == "false" || s == "0" || s == "no" || s == "off") {
    *out = false;
  } else {
    if (error) *error = "option '" + key + "': expected true or false, got '" + s + "'";
    return false;
  }
  return true;
}

bool Options::GetString(const std::string& key, const std::string& fallback, std::string* out) const {
  auto it = values_.find(key);
  *out = it == values_.end() ? fallback : it->second;
  return true;
}

std::vector<std::string> Options::UnknownKeys(const std::vector<std::string>& known) const {
  std::vector<std::string> unknown;
  for (const auto& kv : values_) {
    if (std::find(known.begin(), known.end(), kv.first) == known.end()) unknown.push_back(kv.first);
  }
  return unknown;
}

std::string Options::ToString() const {
  std::string s;
  for (const auto& kv : values_) {
    if (!s.empty()) s += ';';
    s += kv.first + '=' + kv.second;
  }
  return s;
}

}  // namespace vsplan
