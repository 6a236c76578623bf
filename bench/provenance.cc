#include "bench/provenance.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "bench/files.h"
#include "vsplan_build_info.h"
#include "vsplan_git.h"

namespace vsplan {

namespace fs = std::filesystem;

std::string GitDescribe() { return VSPLAN_GIT_DESCRIBE; }
const char* VersionNumber() { return VSPLAN_VERSION; }
std::string GitRevision() { return VSPLAN_GIT_REVISION; }

std::string LibrariesJson() {
  auto v = [](const char* s) { return std::string(*s ? s : "unknown"); };
  const nlohmann::ordered_json j = {{"eigen", v(VSPLAN_EIGEN_VERSION)},    {"ompl", v(VSPLAN_OMPL_VERSION)},
                                    {"nlopt", v(VSPLAN_NLOPT_VERSION)},    {"ceres", v(VSPLAN_CERES_VERSION)},
                                    {"opencv", v(VSPLAN_OPENCV_VERSION)},  {"yaml-cpp", v(VSPLAN_YAML_CPP_VERSION)},
                                    {"cli11", v(VSPLAN_CLI11_VERSION)},    {"nlohmann-json", v(VSPLAN_NLOHMANN_JSON_VERSION)}};
  return j.dump();
}

std::string VersionText() {
  std::ostringstream os;
  os << "vsplan " << VSPLAN_VERSION << " (" << GitDescribe() << ")\n";
  const auto libs = nlohmann::ordered_json::parse(LibrariesJson());
  for (const auto& kv : libs.items()) os << "  " << kv.key() << " " << kv.value().get<std::string>() << "\n";
  os << "  compiler " << VSPLAN_CXX_COMPILER << ", " << VSPLAN_BUILD_TYPE << " [" << VSPLAN_CXX_FLAGS << "]\n";
  return os.str();
}

namespace {

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

std::string BuildFlags() {
  std::string s;
#ifdef __OPTIMIZE__
  s += "optimised";
#else
  s += "not optimised";
#endif
#ifdef NDEBUG
  s += ", NDEBUG";
#else
  s += ", assertions on";
#endif
  return s;
}

// CMAKE_BUILD_TYPE from the CMakeCache.txt beside the running executable (the build folder), else from the
// compiler flags.
std::string BuildType() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    std::ifstream cache(exe.parent_path() / "CMakeCache.txt");
    std::string line;
    while (std::getline(cache, line)) {
      if (line.rfind("CMAKE_BUILD_TYPE:", 0) == 0) {
        const auto eq = line.find('=');
        if (eq != std::string::npos && eq + 1 < line.size()) return line.substr(eq + 1);
      }
    }
  }
#if defined(__OPTIMIZE__) && defined(NDEBUG)
  return "Release (from the flags)";
#elif !defined(__OPTIMIZE__) && !defined(NDEBUG)
  return "Debug (from the flags)";
#else
  return "unknown";
#endif
}

}  // namespace

std::string CpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto c = line.find(':');
      if (c != std::string::npos) return Trim(line.substr(c + 1));
    }
  }
  return "unknown";
}

std::string Hostname() {
  char buf[256] = {0};
  if (::gethostname(buf, sizeof buf - 1) != 0 || buf[0] == '\0') return "unknown";
  return buf;
}

std::string Utc(std::time_t t, const char* fmt) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, fmt, &tm);
  return buf;
}

bool ManifestValue(const std::string& manifest_text, const std::string& key, std::string* json) {
  // ordered: a value read back and written again keeps its members' order.
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(manifest_text, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || !j.contains(key)) return false;
  *json = j[key].dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
  return true;
}

std::string JsonUnquote(const std::string& json) {
  const nlohmann::json j = nlohmann::json::parse(json, nullptr, /*allow_exceptions=*/false);
  if (j.is_string()) return j.get<std::string>();
  return json;
}

bool WriteManifest(const std::string& dir, const ManifestInfo& info, long rows, std::string* error) {
  using Json = nlohmann::ordered_json;
  auto parse_or_empty = [](const std::string& text) {
    Json j = Json::parse(text.empty() ? std::string("{}") : text, nullptr, /*allow_exceptions=*/false);
    return j.is_discarded() ? Json::object() : j;
  };
  auto finite_or_null = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
  const Json::error_handler_t replace = Json::error_handler_t::replace;
  Json js = Json::object();
  js["tool"] = "vsplan bench";
  js["suite"] = info.suite_name;
  js["suite_file"] = info.suite_file;
  js["cases_total"] = info.cases_total;
  js["cases_in_runs_csv"] = rows;
  js["cases_hash"] = info.cases_hash;
  js["partial"] = info.partial;
  js["shard"] = info.shard;
  if (!info.merged_from.empty()) js["merged_from"] = info.merged_from;
  js["jobs"] = info.jobs;
  js["started_utc"] = Utc(info.started, "%Y-%m-%dT%H:%M:%SZ");
  js["wall_time_s"] = finite_or_null(std::round(info.wall_time_s * 1e3) / 1e3);
  js["git_describe"] = GitDescribe();
  js["git_revision"] = GitRevision();
  js["build_type"] = BuildType();
  js["build_flags"] = BuildFlags();
js["compiler"] = VSPLAN_CXX_COMPILER;
  js["cxx_flags"] = VSPLAN_CXX_FLAGS;
  js["libraries"] = parse_or_empty(LibrariesJson());
  js["hostname"] = Hostname();
  js["cpu_model"] = CpuModel();
  js["hardware_concurrency"] = std::thread::hardware_concurrency();
  js["plan_time_limit_s"] = finite_or_null(info.plan_time_limit_s);
  js["budget"] = {{"time_s", info.budget_time_s > 0.0 ? Json(info.budget_time_s) : Json(nullptr)},
                  {"max_iterations", info.budget_iterations > 0 ? Json(info.budget_iterations) : Json(nullptr)}};
  js["ompl_seed"] = info.ompl_seed;
  js["seeds"] = parse_or_empty(info.seeds_json);
  js["cases"] = parse_or_empty(info.cases_json);
  Json plugins = Json::array();
  for (const auto& p : info.plugins) plugins.push_back({{"path", p.first}, {"fnv1a", p.second}});
  js["plugins"] = plugins;
  js["suite_text"] = info.suite_text;
  // Invalid UTF-8 (a name in some other encoding) becomes U+FFFD instead of an exception or invalid JSON.
  return WriteFileAtomically(dir + "/manifest.json", js.dump(2, ' ', false, replace) + "\n", error);
}

}  // namespace vsplan
