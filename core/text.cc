#include "core/text.h"

#include <cctype>
#include <charconv>
#include <cerrno>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace vsplan {

namespace {

bool IsDigit(char c) { return c >= '0' && c <= '9'; }

// [-+]? (D+ [. D*] | . D+) ([eE] [-+]? D+)?, the whole text. *nonzero: a mantissa digit other than 0.
bool IsDecimalForm(const std::string& s, bool* nonzero) {
  size_t i = 0;
  *nonzero = false;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  size_t digits = 0;
  auto mantissa_digits = [&]() {
    for (; i < s.size() && IsDigit(s[i]); ++i, ++digits) *nonzero = *nonzero || s[i] != '0';
  };
  mantissa_digits();
  if (i < s.size() && s[i] == '.') {
    ++i;
    mantissa_digits();
  }
  if (digits == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    const size_t first = i;
    while (i < s.size() && IsDigit(s[i])) ++i;
    if (i == first) return false;
  }
  return i == s.size();
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The YAML / C spellings of NaN and infinity (".nan", ".inf", "-.Inf", "nan", "infinity", ...).
bool IsNonFiniteSpelling(const std::string& text) {
  std::string s = Lower(text);
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) s.erase(0, 1);
  if (!s.empty() && s[0] == '.') s.erase(0, 1);
  return s == "nan" || s == "inf" || s == "infinity";
}

std::string Quoted(const std::string& s) { return "'" + s + "'"; }

}  // namespace

bool ParseDecimal(const std::string& text, double* out, std::string* problem) {
  if (IsNonFiniteSpelling(text)) {
    *problem = "expected a finite number, got " + Quoted(text);
    return false;
  }
  bool nonzero = false;
  if (!IsDecimalForm(text, &nonzero)) {
    *problem = "expected a number, got " + Quoted(text);
    const std::string l = Lower(text);
    const size_t b = !l.empty() && (l[0] == '+' || l[0] == '-') ? 1 : 0;
    if (l.compare(b, 2, "0x") == 0 || l.compare(b, 2, "0o") == 0 || l.compare(b, 2, "0b") == 0) {
      *problem += " (only decimal numbers are accepted, no hexadecimal, octal or binary forms)";
    }
    return false;
  }
  errno = 0;
  const double v = std::strtod(text.c_str(), nullptr);
  if (!std::isfinite(v)) {
    *problem = "expected a finite number, got " + Quoted(text) + " (out of the range of a double, |v| > 1.8e308)";
    return false;
  }
  if ((v == 0.0 && nonzero) || (v != 0.0 && std::fabs(v) < DBL_MIN)) {
    *problem = Quoted(text) + " is too small to represent (0 < |v| < 2.2e-308): write 0 or a larger value";
    return false;
  }
  *out = v;
  return true;
}

bool ParseDecimalInteger(const std::string& text, long long lo, long long hi, long long* out,
                         std::string* problem) {
  const std::string range = "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                            Quoted(text);
  size_t i = !text.empty() && (text[0] == '+' || text[0] == '-') ? 1 : 0;
  bool digits_only = i < text.size();
  for (size_t k = i; k < text.size(); ++k) digits_only = digits_only && IsDigit(text[k]);
  if (digits_only) {
    errno = 0;
    const long long v = std::strtoll(text.c_str(), nullptr, 10);
    if (errno == ERANGE || v < lo || v > hi) {
      *problem = range;
      return false;
    }
    *out = v;
    return true;
  }
  double d = 0.0;
  if (!ParseDecimal(text, &d, problem)) {
    const std::string from = "a number", to = "an integer";
    const size_t at = problem->find(from);
    if (at != std::string::npos) problem->replace(at, from.size(), to);
    return false;
  }
  if (d != std::floor(d)) {
    *problem = "expected an integer, got " + Quoted(text);
    return false;
  }
  // Compared as doubles first: a value beyond the long long range is never converted.
  if (d < static_cast<double>(lo) || d > static_cast<double>(hi) || std::fabs(d) > 9007199254740992.0) {
    *problem = std::fabs(d) > 9007199254740992.0 && d >= static_cast<double>(lo) && d <= static_cast<double>(hi)
                   ? "expected an integer written with its digits (above 2^53 a float form is inexact), got " +
                         Quoted(text)
                   : range;
    return false;
  }
  const long long v = static_cast<long long>(d);
  if (v < lo || v > hi) {
    *problem = range;
    return false;
  }
  *out = v;
  return true;
}

bool ParseUnsigned64(const std::string& text, std::uint64_t* out, std::string* problem) {
  bool digits_only = !text.empty();
  for (char c : text) digits_only = digits_only && IsDigit(c);
  if (!digits_only) {
    bool signed_integer = text.size() > 1 && (text[0] == '-' || text[0] == '+');
    for (size_t k = 1; k < text.size(); ++k) signed_integer = signed_integer && IsDigit(text[k]);
    *problem = signed_integer ? "must be an integer in [0, 18446744073709551615], got " + Quoted(text)
                              : "expected an unsigned integer (digits only), got " + Quoted(text);
    return false;
  }
  errno = 0;
  const unsigned long long v = std::strtoull(text.c_str(), nullptr, 10);
  if (errno == ERANGE) {
    *problem = "must be an integer in [0, 18446744073709551615], got " + Quoted(text);
    return false;
  }
  *out = static_cast<std::uint64_t>(v);
  return true;
}

void AppendShortestNumber(double v, std::string* out) {
  if (!std::isfinite(v)) return;
  char buf[32];  // the longest shortest form is 24 characters ("-2.2250738585072014e-308")
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, v);
  out->append(buf, r.ptr);
}

std::string ShortestNumber(double v) {
  std::string s;
  AppendShortestNumber(v, &s);
  return s;
}

std::string OneLineMessage(const std::string& text) {
  std::string o;
  o.reserve(text.size());
  for (const char ch : text) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (c >= 0x20 && c != 0x7f) {
      o += ch;
    } else if (c == '\n') {
      o += "\\n";
    } else if (c == '\r') {
      o += "\\r";
    } else if (c == '\t') {
      o += "\\t";
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      o += buf;
    }
  }
  return o;
}

}  // namespace vsplan
