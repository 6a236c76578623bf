#include "bench/ompl_log.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "bench/csv.h"
#include "bench/files.h"
#include "core/status.h"

namespace vsplan {

namespace {

std::string Num(double v, const char* fmt = "%.10g") { return CsvNumber(v, fmt); }

// One token (the script reads the last whitespace-separated word of some lines), no ';' (its separator).
std::string Token(const std::string& s) {
  std::string o;
  for (char c : s) o += (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == ';') ? '_' : c;
  return o.empty() ? "-" : o;
}

// The experiment's setup block: the group, and the suite's text referred to (suite.yaml beside the log).
std::string SetupText(const ManifestInfo& info, const std::string& group) {
  return "scenario group " + Token(group) + " of the suite in suite.yaml beside this log (" +
         std::to_string(info.suite_text.size()) + " bytes, cases_hash " +
         Token(info.cases_hash.empty() ? "-" : info.cases_hash) + ")\n";
}

}  // namespace

std::string OmplLogName(const std::string& group) {
  std::string o = "ompl_";
  for (char c : group) o += (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-') ? c : '_';
  return o + ".log";
}

bool WriteOmplLogs(const std::string& dir, const ManifestInfo& info, const Runs& runs, std::string* error) {
  const std::vector<Status>& statuses = AllStatuses();
  for (size_t g = 0; g < runs.groups.size(); ++g) {
    std::vector<const Runs::Row*> rows;
    std::vector<int> configs;
    double total_s = 0.0;
    for (const auto& r : runs.rows) {
      if (static_cast<size_t>(r.group) != g) continue;
      rows.push_back(&r);
      if (std::find(configs.begin(), configs.end(), r.config) == configs.end()) configs.push_back(r.config);
    }
    const auto metric = [&](const std::string& name) {
      const auto it = std::find(runs.metric_names.begin(), runs.metric_names.end(), name);
      return it == runs.metric_names.end() ? -1 : static_cast<int>(it - runs.metric_names.begin());
    };
    const int plan_ms = metric("plan_time_ms"), sim_ms = metric("sim_time_ms");
    long max_runs = 0;
    for (int c : configs) {
      long n = 0;
      for (const auto* r : rows) n += r->config == c;
      max_runs = std::max(max_runs, n);
    }
    for (const auto* r : rows) {
      for (int k : {plan_ms, sim_ms}) {
        if (k >= 0 && std::isfinite(r->m[static_cast<size_t>(k)])) total_s += r->m[static_cast<size_t>(k)] / 1e3;
      }
    }
    // Written as it is formatted, in pieces of about 64 KB: the log of a large suite is never whole in memory.
    AtomicFile file(dir + "/" + OmplLogName(runs.groups[g]));
    std::ostringstream os;
    const auto flush = [&file, &os] {
      file.Write(os.str());
      os.str("");
    };
    os << "vsplan version " << Token(std::string(VersionNumber()) + "+" + GitDescribe()) << "\n";
    os << "Experiment " << Token(info.suite_name + "/" + runs.groups[g]) << "\n";
    os << "4 experiment properties\n";
    os << "suite TEXT = " << Token(info.suite_name) << "\n";
    os << "scenario_group TEXT = " << Token(runs.groups[g]) << "\n";
    os << "vsplan_revision TEXT = " << Token(GitRevision()) << "\n";
    os << "cases_hash TEXT = " << Token(info.cases_hash.empty() ? "-" : info.cases_hash) << "\n";
    os << "Running on " << Token(Hostname()) << "\n";
    os << "Starting at " << Utc(info.started, "%Y-%b-%d %H:%M:%S") << "\n";
    // The setup block names the suite, whose text is once in the folder (suite.yaml, manifest.json), not in
    // every log: a suite of N scenario files writes N logs, each of the size of its own group's runs.
    os << "<<<|\n" << SetupText(info, runs.groups[g]) << "|>>>\n";
    os << "<<<|\n" << CpuModel() << "\n|>>>\n";
    os << info.ompl_seed << " is the random seed\n";
    os << info.plan_time_limit_s << " seconds per run\n";
    os << "0 MB per run\n";
    os << max_runs << " runs per planner\n";
    os << Num(total_s) << " seconds spent to collect the data\n";
    os << "2 enum types\nstatus";
    for (Status s : statuses) os << '|' << ToString(s);
    os << "\nvariant";
    for (const auto& v : runs.variants) os << '|' << Token(v);
    os << "\n" << configs.size() << " planners\n";
    for (int c : configs) {
      os << runs.configs[static_cast<size_t>(c)] << "\n";
      // The planner's options as its settings (Planner Arena shows them; the script joins these lines).
      std::vector<std::string> settings;
      std::istringstream opts(runs.config_options[static_cast<size_t>(c)]);
      std::string kv;
      while (std::getline(opts, kv, ';')) {
        const auto eq = kv.find('=');
        if (eq != std::string::npos) settings.push_back(Token(kv.substr(0, eq)) + " TEXT = " + Token(kv.substr(eq + 1)));
      }
      os << settings.size() << " common properties\n";
      for (const auto& s : settings) os << s << "\n";
      os << (8 + runs.metric_names.size()) << " properties for each run\n";
      os << "time REAL\nsolved BOOLEAN\nstatus ENUM\nsuccess BOOLEAN\nvariant ENUM\nrepetition INTEGER\n"
            "case_index INTEGER\nseed INTEGER\n";
      for (const auto& m : runs.metric_names) os << m << (m == "n_poses" || m == "iterations" ? " INTEGER\n" : " REAL\n");
      long n = 0;
      for (const auto* r : rows) n += r->config == c;
      os << n << " runs\n";
      for (const auto* r : rows) {
        if (r->config != c) continue;
        const long status_index = std::find(statuses.begin(), statuses.end(), r->status) - statuses.begin();
        os << (plan_ms >= 0 ? Num(r->m[static_cast<size_t>(plan_ms)] / 1e3) : "") << "; "
           << (r->plan_status == Status::kSuccess && r->plan_ok ? 1 : 0) << "; " << status_index << "; "
           << (r->status == Status::kSuccess ? 1 : 0) << "; " << r->variant << "; " << r->repetition << "; "
           << r->index << "; " << r->seed << "; ";
        for (size_t k = 0; k < runs.metric_names.size(); ++k) os << Num(r->m[k]) << "; ";
        os << "\n";
        if (os.tellp() > (1 << 16)) flush();
      }
      os << ".\n";
    }
    flush();
    if (!file.Commit(error)) return false;
  }
  return true;
}

}  // namespace vsplan
