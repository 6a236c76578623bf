#include "core/yaml_util.h"

#include "core/limits.h"
#include "core/text.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <map>
#include <set>
#include <sstream>

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

namespace vsplan {

std::string YamlErrorMessage(const YAML::Exception& e) {
  // YamlBoundsProblem refuses kMaxYamlDepth levels first; this is what is left should the parser stop earlier.
  if (const auto* deep = dynamic_cast<const YAML::DeepRecursion*>(&e)) {
    return "nesting deeper than " + std::to_string(deep->depth()) +
           " levels of lists and maps, the parser's limit (yaml-cpp: " + e.msg + ")";
  }
  return e.msg;
}

namespace {

// A bound of YamlBoundsProblem exceeded: thrown out of the parser to stop it there.
struct BoundExceeded {
  std::string message;
};

// Text for a message: at most `n` bytes of `s`, then "...".
std::string Clip(const std::string& s, size_t n) { return s.size() <= n ? s : s.substr(0, n) + "..."; }

// The parser's events of one document, with the key path of every node (for messages), the nesting depth and
// the height of every anchored node (what an alias adds to the depth).
class BoundsScanner : public YAML::EventHandler {
 public:
  explicit BoundsScanner(int base_depth) : base_depth_(base_depth) {}

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override { Done(0, nullptr); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    const auto it = heights_.find(anchor);
    const int height = it == heights_.end() ? 0 : it->second;
    if (height > 0) CheckDepth(mark, Depth() + height, " (through an alias)");
    Done(height, nullptr);
  }
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string& value) override {
    if (static_cast<long long>(value.size()) > kMaxScalarBytes) {
      const bool key = !stack_.empty() && stack_.back().map && stack_.back().at_key;
      throw BoundExceeded{Where() + ": a " + (key ? "key" : "value") + " of " + std::to_string(value.size()) +
                          " bytes ('" + Clip(value, 20) + "'), more than the " + std::to_string(kMaxScalarBytes) +
                          " bytes (" + std::to_string(kMaxScalarBytes / 1024) + " KiB) allowed for one scalar"};
    }
    Done(0, &value);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    Open(mark, anchor, false);
  }
  void OnSequenceEnd() override { Close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, YAML::EmitterStyle::value) override {
    Open(mark, anchor, true);
  }
  void OnMapEnd() override { Close(); }

 private:
  struct Frame {
    bool map = false;
    bool at_key = true;  // a map: the next node is a key
    std::string path;    // of this node
    std::string key;     // a map: the last key read
    long items = 0;      // a list: the elements read
    int height = 0;      // the largest height of a child so far
    YAML::anchor_t anchor = 0;
  };

  int Depth() const { return base_depth_ + static_cast<int>(stack_.size()); }

  // The key path of the node that comes next: "a.b[3]" (a key is named by its map); clipped in deep nesting.
  std::string NextPath() const {
    if (stack_.empty()) return "";
    const Frame& f = stack_.back();
    if (f.path.size() >= 3 && f.path.compare(f.path.size() - 3, 3, "...") == 0) return f.path;  // clipped (below)
    std::string p = f.map ? (f.at_key ? f.path : JoinKey(f.path, Clip(f.key, 40)))
                          : f.path + "[" + std::to_string(f.items + 1) + "]";
    if (p.size() <= 120) return p;
    size_t cut = 120;
    while (cut > 0 && p[cut - 1] != ']' && p[cut - 1] != '.') --cut;  // after a whole [N] or key where there is one
    return p.substr(0, cut > 0 ? cut : 120) + "...";
  }
  std::string Where() const {
    const std::string p = NextPath();
    return p.empty() ? "(top level)" : p;
  }

  void CheckDepth(const YAML::Mark& mark, int depth, const char* how) const {
    if (depth <= kMaxYamlDepth) return;
    const std::string at = mark.is_null() ? "" : "line " + std::to_string(mark.line + 1) + ", column " +
                                                     std::to_string(mark.column + 1) + ": ";
    throw BoundExceeded{at + Where() + ": nesting deeper than " + std::to_string(kMaxYamlDepth) +
                        " levels of lists and maps" + how};
  }

  void Open(const YAML::Mark& mark, YAML::anchor_t anchor, bool map) {
    CheckDepth(mark, Depth() + 1, "");
    Frame f;
    f.map = map;
    f.path = NextPath();
    f.anchor = anchor;
    stack_.push_back(std::move(f));
  }

  void Close() {
    const Frame f = std::move(stack_.back());
    stack_.pop_back();
    if (f.anchor != 0) heights_[f.anchor] = f.height + 1;
    Done(f.height + 1, nullptr);
  }

  // A child of height `height` is complete (a scalar's text in `scalar`).
  void Done(int height, const std::string* scalar) {
    if (stack_.empty()) return;
    Frame& f = stack_.back();
    f.height = std::max(f.height, height);
    if (f.map) {
      if (f.at_key) f.key = scalar != nullptr ? *scalar : "?";
      f.at_key = !f.at_key;
    } else {
      ++f.items;
    }
  }

  int base_depth_;
  std::vector<Frame> stack_;
  std::map<YAML::anchor_t, int> heights_;
};

// "1 MiB (1048576 bytes)".
std::string MiB(std::uint64_t bytes) {
  std::ostringstream os;
  os << static_cast<double>(bytes) / 1048576.0 << " MiB (" << bytes << " bytes)";
  return os.str();
}

// The variable kMaxInputEnv in bytes; 0 when it is not set.
bool MaxInputFromEnv(std::uint64_t* bytes, std::string* problem) {
  *bytes = 0;
  const char* v = std::getenv(kMaxInputEnv);
  if (v == nullptr) return true;
  long long mib = 0;
  std::string why;
  if (!ParseDecimalInteger(v, 1, 1048576, &mib, &why)) {
    *problem = std::string(kMaxInputEnv) + " (the size cap of an input file, MiB): " + why;
    return false;
  }
  *bytes = static_cast<std::uint64_t>(mib) * 1048576u;
  return true;
}

}  // namespace

std::string YamlBoundsProblem(const std::string& text, int base_depth) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  BoundsScanner scanner(base_depth);
  try {
    parser.HandleNextDocument(scanner);
  } catch (const BoundExceeded& b) {
    return b.message;
  }
  return "";
}

bool MaxInputBytes(InputKind kind, std::uint64_t* bytes, std::string* problem) {
  if (!MaxInputFromEnv(bytes, problem)) return false;
  if (*bytes == 0) *bytes = static_cast<std::uint64_t>(kind == InputKind::kScenario ? kMaxScenarioFileMiB : kMaxSuiteFileMiB) * 1048576u;
  return true;
}

bool MaxSuiteScenarioTextBytes(std::uint64_t* bytes, std::string* problem) {
  if (!MaxInputFromEnv(bytes, problem)) return false;
  *bytes = std::max<std::uint64_t>(*bytes, static_cast<std::uint64_t>(kMaxSuiteScenarioTextMiB) * 1048576u);
  return true;
}

bool ReadInputFile(const std::string& path, InputKind kind, std::string* text, std::string* problem) {
  std::uint64_t cap = 0;
  if (!MaxInputBytes(kind, &cap, problem)) return false;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    *problem = "cannot read the file: " + std::string(std::strerror(errno));
    return false;
  }
  struct stat st {};
  bool ok = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode);
  if (!ok) {
    *problem = "cannot read the file: not a regular file";
  } else if (static_cast<std::uint64_t>(st.st_size) > cap) {
    ok = false;
    *problem = "the file is " + std::to_string(static_cast<long long>(st.st_size)) + " bytes, more than the " + MiB(cap) +
               " allowed for a " + (kind == InputKind::kScenario ? "scenario" : "suite") + " file (" + kMaxInputEnv +
               "=N raises it to N MiB)";
  } else {
    std::string buf;
    char chunk[65536];
    for (;;) {
      const ssize_t n = ::read(fd, chunk, sizeof chunk);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) {
        ok = false;
        *problem = "cannot read the file: " + std::string(std::strerror(errno));
        break;
      }
      if (n == 0) break;
      buf.append(chunk, static_cast<size_t>(n));
      if (buf.size() > cap) {  // it grew while being read
        ok = false;
        *problem = "the file grew beyond the " + MiB(cap) + " allowed while it was read";
        break;
      }
    }
    if (ok) *text = std::move(buf);
  }
  ::close(fd);
  return ok;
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
