#include "core/yaml_util.h"

#include "core/text.h"

#include <algorithm>
#include <set>

#include <yaml-cpp/depthguard.h>

namespace vsplan {

std::string YamlErrorMessage(const YAML::Exception& e) {
  if (const auto* deep = dynamic_cast<const YAML::DeepRecursion*>(&e)) {
    return "nested too deeply: " + std::to_string(deep->depth()) +
           " levels of lists and maps reached, the parser's limit (yaml-cpp: " + e.msg + ")";
  }
  return e.msg;
}

std::string YamlErrorText(const YAML::Exception& e) {
  const std::string where = e.mark.is_null() ? "" : "line " + std::to_string(e.mark.line + 1) + ", column " +
                                                        std::to_string(e.mark.column + 1) + ": ";
  return where + "invalid YAML: " + YamlErrorMessage(e);
}

std::string DescribeYaml(const YAML::Node& n) {
  if (!n.IsDefined()) return "nothing";
  switch (n.Type()) {
    case YAML::NodeType::Null:
      return "nothing (null)";
    case YAML::NodeType::Scalar:
      return "'" + n.Scalar() + "'";
    case YAML::NodeType::Sequence:
      return "a list of " + std::to_string(n.size());
    case YAML::NodeType::Map:
      return "a map";
    default:
      return "an undefined value";
  }
}

std::string JoinKey(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

bool ParseFiniteDouble(const YAML::Node& n, double* out, std::string* problem) {
  if (!n.IsDefined() || !n.IsScalar()) {
    *problem = "expected a number, got " + DescribeYaml(n);
    return false;
  }
  return ParseDecimal(n.Scalar(), out, problem);
}

bool YamlReader::Fail(const std::string& key, const std::string& problem) {
  if (error_.empty()) error_ = (key.empty() ? "(top level)" : key) + ": " + problem;
  return false;
}

bool YamlReader::FailWith(const std::string& key_and_problem) {
  if (error_.empty()) error_ = key_and_problem;
  return false;
}

bool YamlReader::RequireMap(const YAML::Node& n, const std::string& key) {
  if (n.IsDefined() && n.IsMap()) return true;
  return Fail(key, "expected a map, got " + DescribeYaml(n));
}

bool YamlReader::CheckKeys(const YAML::Node& map, const std::string& path, const std::vector<std::string>& allowed,
                           bool allow_others) {
  if (!RequireMap(map, path)) return false;
  std::set<std::string> seen;
  for (const auto& kv : map) {
    if (!kv.first.IsScalar()) return Fail(path, "keys must be plain names");
    const std::string key = kv.first.Scalar();
    if (!allow_others && std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string known;
      for (const auto& a : allowed) known += (known.empty() ? "" : ", ") + a;
      return Fail(JoinKey(path, key), "unknown key (expected one of: " + known + ")");
    }
    if (!seen.insert(key).second) return Fail(JoinKey(path, key), "duplicate key");
  }
  return true;
}

bool YamlReader::Number(const YAML::Node& n, const std::string& key, double* out, const std::string& where) {
  std::string problem;
  if (ParseFiniteDouble(n, out, &problem)) return true;
  return Fail(key, where + problem);
}

bool YamlReader::Integer(const YAML::Node& n, const std::string& key, long long lo, long long hi, long long* out) {
  if (!n.IsDefined() || !n.IsScalar()) return Fail(key, "expected an integer, got " + DescribeYaml(n));
  std::string problem;
  if (!ParseDecimalInteger(n.Scalar(), lo, hi, out, &problem)) return Fail(key, problem);
  return true;
}

bool YamlReader::Unsigned64(const YAML::Node& n, const std::string& key, std::uint64_t* out) {
  if (!n.IsDefined() || !n.IsScalar()) return Fail(key, "expected an unsigned integer, got " + DescribeYaml(n));
  std::string problem;
  if (!ParseUnsigned64(n.Scalar(), out, &problem)) return Fail(key, problem);
  return true;
}

bool YamlReader::Bool(const YAML::Node& n, const std::string& key, bool* out) {
  bool b = false;
  if (n.IsDefined() && n.IsScalar() && YAML::convert<bool>::decode(n, b)) {
    *out = b;
    return true;
  }
  return Fail(key, "expected true or false, got " + DescribeYaml(n));
}

bool YamlReader::String(const YAML::Node& n, const std::string& key, std::string* out) {
  if (n.IsDefined() && n.IsScalar()) {
    *out = n.Scalar();
    return true;
  }
  return Fail(key, "expected a string, got " + DescribeYaml(n));
}

bool YamlReader::List(const YAML::Node& n, const std::string& key) {
  if (!n.IsDefined() || !n.IsSequence()) return Fail(key, "expected a list, got " + DescribeYaml(n));
  if (n.size() == 0) return Fail(key, "must not be empty");
  return true;
}

}  // namespace vsplan
