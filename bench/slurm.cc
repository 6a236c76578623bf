#include "bench/slurm.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "bench/cli.h"
#include "bench/output_dir.h"
#include "bench/suite.h"
#include "bench/tables.h"
#include "core/text.h"
#include "core/planner.h"

namespace vsplan {

namespace fs = std::filesystem;

namespace {

// A word for bash, in single quotes ('it'\''s').
std::string Quote(const std::string& s) {
  std::string o = "'";
  for (char c : s) {
    if (c == '\'') {
      o += "'\\''";
    } else {
      o += c;
    }
  }
  return o + "'";
}

std::string SelfExe() {
  char buf[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return "vsplan";
  return std::string(buf, static_cast<size_t>(n));
}

// The cases of shard I of N in a suite of `total` cases (indices i with i % N == I - 1).
long ShardSize(long total, int index, int count) {
  const long first = index - 1;
  return first < total ? (total - first + count - 1) / count : 0;
}

// Runs argv (no shell), returns its exit status and its stdout; stderr is kept in *err_text.
int RunCapture(const std::vector<std::string>& argv, std::string* out_text, std::string* err_text) {
  int out_pipe[2], err_pipe[2];
  if (::pipe(out_pipe) != 0) return -1;
  if (::pipe(err_pipe) != 0) {
    ::close(out_pipe[0]);
    ::close(out_pipe[1]);
    return -1;
  }
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    ::dup2(out_pipe[1], 1);
    ::dup2(err_pipe[1], 2);
    ::close(out_pipe[0]);
    ::close(err_pipe[0]);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execvp(args[0], args.data());
    std::fprintf(stderr, "cannot run %s: %s\n", args[0], std::strerror(errno));
    ::_exit(127);
  }
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  auto drain = [](int fd, std::string* to) {
    char buf[4096];
    ssize_t n;
    while ((n = ::read(fd, buf, sizeof buf)) > 0 || (n < 0 && errno == EINTR)) {
      if (n > 0) to->append(buf, static_cast<size_t>(n));
    }
    ::close(fd);
  };
  // sbatch prints little: read stdout then stderr (no deadlock for outputs below the pipe size).
  drain(out_pipe[0], out_text);
  drain(err_pipe[0], err_text);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string OneLineOf(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  for (char& c : s) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return s;
}

// "1-4" or "2,4" (the shards to run).
std::string ArraySpec(const std::vector<int>& shards, int tasks) {
  if (static_cast<int>(shards.size()) == tasks) return "1-" + std::to_string(tasks);
  std::string s;
  for (int i : shards) s += (s.empty() ? "" : ",") + std::to_string(i);
  return s;
}

bool ValidOptionKey(const std::string& k) {
  if (k.empty()) return false;
  for (char c : k) {
    if (!(std::islower(static_cast<unsigned char>(c)) || std::isdigit(static_cast<unsigned char>(c)) || c == '-')) {
      return false;
    }
  }
  return true;
}

}  // namespace

std::vector<int> IncompleteShards(const std::string& shards_dir, int tasks) {
  std::vector<int> todo;
  for (int i = 1; i <= tasks; ++i) {
    const std::string dir = shards_dir + "/s" + std::to_string(i);
    std::ifstream in(dir + "/manifest.json", std::ios::binary);
    bool complete = false;
    if (in) {
      std::ostringstream ss;
      ss << in.rdbuf();
      const auto m = nlohmann::json::parse(ss.str(), nullptr, false);
      if (m.is_object() && m.contains("cases_total") && m.contains("cases_in_runs_csv") && m.contains("shard")) {
        const long total = m["cases_total"].get<long>();
        complete = m["shard"] == std::to_string(i) + "/" + std::to_string(tasks) &&
                   m["cases_in_runs_csv"].get<long>() == ShardSize(total, i, tasks);
      }
    }
    if (!complete) todo.push_back(i);
  }
  return todo;
}

int RunSlurm(const SlurmOptions& o, const Registry& registry, std::ostream& out, std::ostream& err) {
  if (o.tasks < 1 || o.tasks > 100000) {
    err << "vsplan: bench: --slurm " << o.tasks << ": expected a number of array tasks in [1, 100000]\n";
    return kExitBadInput;
  }
  if (o.cpus_per_task < 1 || o.cpus_per_task > 4096) {
    err << "vsplan: bench: --slurm-cpus " << o.cpus_per_task << ": expected 1 to 4096\n";
    return kExitBadInput;
  }
  for (const std::string* v : {&o.time, &o.mem, &o.partition}) {
    if (v->find_first_of("\n\r'\"\\ ") != std::string::npos) {
      err << "vsplan: bench: a Slurm resource value holds a space, a quote or a newline: '" << OneLineOf(*v) << "'\n";
      return kExitBadInput;
    }
  }
  std::vector<std::string> extra;
  for (const auto& kv : o.extra) {
    const auto eq = kv.find('=');
    const std::string k = kv.substr(0, eq);
    if (eq == std::string::npos || !ValidOptionKey(k) || kv.find_first_of("\n\r") != std::string::npos) {
      err << "vsplan: bench: --slurm-option '" << OneLineOf(kv)
          << "': expected KEY=VALUE with KEY an sbatch long option name (e.g. account=proj, qos=short)\n";
      return kExitBadInput;
    }
    extra.push_back("#SBATCH --" + kv);
  }
  // The suite is checked here, on the submitting machine, so that a bad suite fails now and not in 4 jobs.
  Suite suite;
  std::string error;
  if (!LoadSuite(o.suite_path, registry, &suite, &error)) {
    err << "vsplan: " << OneLineMessage(error) << '\n';
    return kExitBadInput;
  }
  if (!CheckOutputTarget(o.out_dir, OutputKind::kMerge, &error)) {
    err << "vsplan: bench --slurm: " << OneLineMessage(error) << '\n';
    return kExitBadInput;
  }
  std::error_code ec;
  const fs::path out_abs = fs::absolute(o.out_dir, ec).lexically_normal();
  fs::path out_path = out_abs;
  if (out_path.filename().empty()) out_path = out_path.parent_path();
  const fs::path work = out_path.string() + ".slurm";
  const fs::path logs = work / "logs", shards = work / "shards";
  // DIR.slurm: new, or one written for the same number of tasks (then only incomplete shards are resubmitted).
  if (!CheckOutputTarget(work.string(), OutputKind::kSlurm, &error)) {
    err << "vsplan: bench --slurm: " << OneLineMessage(error) << '\n';
    return kExitBadInput;
  }
  OutputKind kind;
  std::string marker;
  if (ReadMarker(work.string(), &kind, &marker)) {
    const auto m = nlohmann::json::parse(marker, nullptr, false);
    if (m.is_object() && m.value("tasks", 0) != o.tasks) {
      err << "vsplan: bench --slurm: " << work.string() << " was started with " << m.value("tasks", 0)
          << " tasks, not " << o.tasks << " (the shards would not match); refused, nothing changed\n";
      return kExitBadInput;
    }
  }
  fs::create_directories(logs, ec);
  if (!ec) fs::create_directories(shards, ec);
  if (ec) {
    err << "vsplan: " << work.string() << ": cannot create: " << ec.message() << '\n';
    return kExitIoError;
  }
  const nlohmann::json m = {{"vsplan_output", "slurm"}, {"tasks", o.tasks}, {"suite", fs::absolute(o.suite_path).string()},
                            {"out", out_path.string()}};
  if (!WriteFileAtomically((work / kOutputMarker).string(), m.dump() + "\n", &error)) {
    err << "vsplan: " << OneLineMessage(error) << '\n';
    return kExitIoError;
  }

  const std::string exe = SelfExe(), suite_abs = fs::absolute(o.suite_path).lexically_normal().string();
  const std::string name = "vsplan-" + suite.name;
  auto header = [&](std::ostream& s, const std::string& job_name) {
    s << "#!/bin/bash\n";
    s << "# Written by vsplan bench --slurm (docs/bench.md, \"On a Slurm cluster\"). Shared filesystem assumed:\n";
    s << "# every node sees " << work.string() << ", the suite and the vsplan binary at these paths.\n";
    s << "#SBATCH --job-name=" << job_name << "\n";
    s << "#SBATCH --time=" << o.time << "\n";
    if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << "\n";
    for (const auto& line : extra) s << line << "\n";
  };
  std::ostringstream array;
  header(array, name);
  array << "#SBATCH --array=1-" << o.tasks << "\n";
  array << "#SBATCH --cpus-per-task=" << o.cpus_per_task << "\n";
  array << "#SBATCH --mem=" << o.mem << "\n";
  array << "#SBATCH --output=" << (logs / "task-%a.log").string() << "\n";
  array << "set -euo pipefail\n";
  array << "i=$SLURM_ARRAY_TASK_ID\n";
  array << "# --resume: a task that was cut short (time limit, preemption) continues where it stopped.\n";
  array << "exec " << Quote(exe) << " bench " << Quote(suite_abs) << " --out " << Quote(shards.string())
        << "/s$i --shard $i/" << o.tasks << " --jobs \"${SLURM_CPUS_PER_TASK:-" << o.cpus_per_task
        << "}\" --resume\n";
  std::ostringstream merge;
  header(merge, name + "-merge");
  merge << "#SBATCH --cpus-per-task=1\n";
  merge << "#SBATCH --mem=" << o.mem << "\n";
  merge << "#SBATCH --output=" << (logs / "merge.log").string() << "\n";
  merge << "set -euo pipefail\n";
  merge << "exec " << Quote(exe) << " bench merge --out " << Quote(out_path.string());
  for (int i = 1; i <= o.tasks; ++i) merge << " " << Quote((shards / ("s" + std::to_string(i))).string());
  merge << "\n";
  const std::string array_path = (work / "array.sbatch").string(), merge_path = (work / "merge.sbatch").string();
  if (!WriteFileAtomically(array_path, array.str(), &error) || !WriteFileAtomically(merge_path, merge.str(), &error)) {
    err << "vsplan: " << OneLineMessage(error) << '\n';
    return kExitIoError;
  }

  const std::vector<int> todo = IncompleteShards(shards.string(), o.tasks);
  const char* env_sbatch = std::getenv("VSPLAN_SBATCH");
  const std::string sbatch = env_sbatch != nullptr && *env_sbatch ? env_sbatch : o.sbatch;
  std::vector<std::string> array_cmd = {sbatch, "--parsable", "--array=" + ArraySpec(todo, o.tasks), array_path};
  auto show = [](const std::vector<std::string>& cmd) {
    std::string s;
    for (const auto& a : cmd) s += (s.empty() ? "" : " ") + a;
    return s;
  };
  out << "slurm: " << work.string() << ": " << todo.size() << " of " << o.tasks << " shards to run"
      << (todo.empty() ? " (all complete: the merge only)" : "") << '\n';
  if (o.dry_run) {
    if (!todo.empty()) out << "slurm: would run: " << show(array_cmd) << '\n';
    out << "slurm: would run: " << sbatch << " --parsable" << (todo.empty() ? "" : " --dependency=afterok:ARRAY_JOB_ID")
        << " " << merge_path << '\n';
    return kExitOk;
  }
  auto submit = [&](const std::vector<std::string>& cmd, std::string* job) {
    std::string so, se;
    const int rc = RunCapture(cmd, &so, &se);
    so = OneLineOf(so);
    const std::string id = so.substr(0, so.find(';'));  // --parsable: "JOBID" or "JOBID;CLUSTER"
    if (rc != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
      err << "vsplan: bench --slurm: `" << show(cmd) << "` failed (exit " << rc << "): " << OneLineMessage(OneLineOf(se + " " + so))
          << '\n';
      return false;
    }
    *job = id;
    return true;
  };
  std::string array_job, merge_job;
  if (!todo.empty() && !submit(array_cmd, &array_job)) return kExitSubmitFailed;
  std::vector<std::string> merge_cmd = {sbatch, "--parsable"};
  if (!array_job.empty()) merge_cmd.push_back("--dependency=afterok:" + array_job);
  merge_cmd.push_back(merge_path);
  if (!submit(merge_cmd, &merge_job)) {
    if (!array_job.empty()) err << "vsplan: bench --slurm: the array job " << array_job << " was submitted\n";
    return kExitSubmitFailed;
  }
  if (!array_job.empty()) {
    out << "slurm: array job " << array_job << " (tasks " << ArraySpec(todo, o.tasks) << " of " << o.tasks
        << "), logs " << (logs / "task-N.log").string() << '\n';
  }
  out << "slurm: merge job " << merge_job << (array_job.empty() ? "" : " (afterok:" + array_job + ")") << " -> "
      << out_path.string() << '\n';
  return kExitOk;
}

}  // namespace vsplan
