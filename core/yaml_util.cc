#include "core/yaml_util.h"

namespace vsplan {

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

}  // namespace vsplan
