// Small helpers shared by the YAML readers (scenario files, suite files): how a node is named in a message.
#pragma once

#include <string>

#include <yaml-cpp/yaml.h>

namespace vsplan {

// "'abc'", "a list of 3", "a map", "nothing": what was found where something else was expected.
std::string DescribeYaml(const YAML::Node& n);
// "a.b" from "a" and "b" ("b" when the path is empty): key paths in messages.
std::string JoinKey(const std::string& path, const std::string& key);

}  // namespace vsplan
