// Small helpers shared by the YAML readers (scenario files, suite files): how a node is named in a message.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace vsplan {

// "'abc'", "a list of 3", "a map", "nothing": what was found where something else was expected.
std::string DescribeYaml(const YAML::Node& n);
// "a.b" from "a" and "b" ("b" when the path is empty): key paths in messages.
std::string JoinKey(const std::string& path, const std::string& key);

// yaml-cpp's message of a parse error, naming the depth when the nesting is too deep (yaml-cpp's
// DeepRecursion says only "bad file").
std::string YamlErrorMessage(const YAML::Exception& e);
// "line L, column C: invalid YAML: MESSAGE" (without the position when yaml-cpp gives none).
std::string YamlErrorText(const YAML::Exception& e);

// The bounds of YAML input (core/limits.h, docs/scenario.md "Limits"), checked on the parser's events of the first
// document before any tree is built: at most kMaxYamlDepth nested lists and maps (an alias counts with the depth
// of the node it names) and kMaxScalarBytes per scalar. "" within them, else one line without the source:
//   "line 1, column 65: camera[1][1]...: nesting deeper than 64 levels of lists and maps"
//   "description: a value of 104857600 bytes ('aaaa...'), more than the 65536 bytes (64 KiB) allowed for one scalar"
// `base_depth`: the levels around the text (a --set value under key.path: the path's length). Invalid YAML
// throws the YAML::Exception that YAML::Load would.
std::string YamlBoundsProblem(const std::string& text, int base_depth = 0);

// The size cap of one input file (core/limits.h): the environment variable kMaxInputEnv in MiB when set, else
// kMaxScenarioFileMiB or kMaxSuiteFileMiB. False with *problem naming the variable when it is malformed.
enum class InputKind { kScenario, kSuite };
bool MaxInputBytes(InputKind kind, std::uint64_t* bytes, std::string* problem);
// The cap of the scenario files one suite reads together (kMaxSuiteScenarioTextMiB, or the variable if larger).
bool MaxSuiteScenarioTextBytes(std::uint64_t* bytes, std::string* problem);
// Reads the regular file `path` whole, its size checked against MaxInputBytes(kind) on the open file before
// reading (and no more than the cap read, should it grow). False with *problem, without the path:
// "cannot read the file", "cannot read the file: REASON" or
// "the file is 17825792 bytes, more than the 1 MiB (1048576 bytes) allowed for a scenario file (VSPLAN_MAX_INPUT_MB=N raises it)".
bool ReadInputFile(const std::string& path, InputKind kind, std::string* text, std::string* problem);

// Strict parse of a whole scalar as a finite decimal double (ParseDecimal, core/text.h). Sets *problem.
bool ParseFiniteDouble(const YAML::Node& n, double* out, std::string* problem);

// Reads a YAML tree with key paths for the messages; the first failure is kept in error() as "KEY: problem"
// ("(top level)" for the empty key). Shared by the scenario and the suite readers.
class YamlReader {
 public:
  const std::string& error() const { return error_; }
  bool Fail(const std::string& key, const std::string& problem);
  bool FailWith(const std::string& key_and_problem);  // a message that already names its key
  bool RequireMap(const YAML::Node& n, const std::string& key);
  // `map` must be a map whose keys are all in `allowed` (any key with allow_others), each once.
  bool CheckKeys(const YAML::Node& map, const std::string& path, const std::vector<std::string>& allowed,
                 bool allow_others = false);
  // `where` prefixes the problem ("point 3: ").
  bool Number(const YAML::Node& n, const std::string& key, double* out, const std::string& where = "");
  // An integer in [lo, hi]; an integral value written as a float ("1e6") is accepted (ParseDecimalInteger).
  bool Integer(const YAML::Node& n, const std::string& key, long long lo, long long hi, long long* out);
  bool Unsigned64(const YAML::Node& n, const std::string& key, std::uint64_t* out);
  bool Bool(const YAML::Node& n, const std::string& key, bool* out);
  bool String(const YAML::Node& n, const std::string& key, std::string* out);
  bool List(const YAML::Node& n, const std::string& key);  // a non-empty list

 private:
  std::string error_;
};

}  // namespace vsplan
