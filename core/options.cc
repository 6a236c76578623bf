#include "core/options.h"

#include "core/text.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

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

bool Bound::Holds(double v) const {
  if (!std::isfinite(v)) return false;
  const bool lo_ok = lo_open ? v > lo : v >= lo;
  const bool hi_ok = hi_open ? v < hi : v <= hi;
  return lo_ok && hi_ok;
}

std::string Bound::Text() const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi) {
    return std::string("in ") + (lo_open ? "(" : "[") + OptionNumber(lo) + ", " + OptionNumber(hi) +
           (hi_open ? ")" : "]");
  }
  if (has_lo) return (lo_open ? "> " : ">= ") + OptionNumber(lo);
  if (has_hi) return (hi_open ? "< " : "<= ") + OptionNumber(hi);
  return "finite";
}

std::string OptionNumber(double v) {
  char buf[40];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  std::string s = buf;
  if (s.find('e') != std::string::npos && v == std::floor(v) && std::abs(v) < 1e15) {
    std::snprintf(buf, sizeof buf, "%.0f", v);  // 40, not 4e+01
    return buf;
  }
  // 1e-06 -> 1e-6, 1e+20 -> 1e20
  const auto e = s.find('e');
  if (e != std::string::npos) {
    std::string mantissa = s.substr(0, e), exponent = s.substr(e + 1);
    std::string sign;
    if (!exponent.empty() && (exponent[0] == '-' || exponent[0] == '+')) {
      if (exponent[0] == '-') sign = "-";
      exponent = exponent.substr(1);
    }
    while (exponent.size() > 1 && exponent[0] == '0') exponent = exponent.substr(1);
    s = mantissa + "e" + sign + exponent;
  }
  return s;
}

std::string OptionChoices(const std::vector<std::string>& names) {
  std::string s;
  for (size_t i = 0; i < names.size(); ++i) {
    if (i > 0) s += i + 1 == names.size() ? " or " : ", ";
    s += names[i];
  }
  return s;
}

}  // namespace vsplan
