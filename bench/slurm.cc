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

namespace {

// The resources and the extra sbatch options (as "#SBATCH --KEY=VALUE" lines): kExitOk, or kExitBadInput
// with the message on err.
int CheckResources(const SlurmOptions& o, std::vector<std::string>* extra, std::ostream& err) {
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
  for (const auto& kv : o.extra) {
    const auto eq = kv.find('=');
    const std::string k = kv.substr(0, eq);
    if (eq == std::string::npos || !ValidOptionKey(k) || kv.find_first_of("\n\r") != std::string::npos) {
      err << "vsplan: bench: --slurm-option '" << OneLineOf(kv)
          << "': expected KEY=VALUE with KEY an sbatch long option name (e.g. account=proj, qos=short)\n";
      return kExitBadInput;
    }
    extra->push_back("#SBATCH --" + kv);
  }
  return kExitOk;
}

// DIR (the merged output), DIR.slurm and its logs/ and shards/.
struct SlurmPaths {
  fs::path out, work, logs, shards;
};

// Checks the output targets and prepares DIR.slurm: new, or one written for the same number of tasks (then
// only incomplete shards are resubmitted). kExitOk, or the exit code with the message on err.
int PrepareWorkDir(const SlurmOptions& o, SlurmPaths* p, std::ostream& err) {
  std::string error, out;
  // The folder the merge will write is the one checked (ResolveOutputPath, bench/output_dir.h).
  if (!CheckOutputTarget(o.out_dir, OutputKind::kMerge, &error, &out)) {
    err << "vsplan: bench --slurm: " << OneLineMessage(error) << '\n';
    return kExitBadInput;
  }
  std::error_code ec;
  p->out = out;
  p->work = p->out.string() + ".slurm";
  p->logs = p->work / "logs";
  p->shards = p->work / "shards";
  if (!CheckOutputTarget(p->work.string(), OutputKind::kSlurm, &error)) {
    err << "vsplan: bench --slurm: " << OneLineMessage(error) << '\n';
    return kExitBadInput;
  }
  OutputKind kind;
  std::string marker;
  if (ReadMarker(p->work.string(), &kind, &marker)) {
    const auto m = nlohmann::json::parse(marker, nullptr, false);
    if (m.is_object() && m.value("tasks", 0) != o.tasks) {
      err << "vsplan: bench --slurm: " << p->work.string() << " was started with " << m.value("tasks", 0)
          << " tasks, not " << o.tasks << " (the shards would not match); refused, nothing changed\n";
      return kExitBadInput;
    }
  }
  fs::create_directories(p->logs, ec);
  if (!ec) fs::create_directories(p->shards, ec);
  if (ec) {
    err << "vsplan: " << p->work.string() << ": cannot create: " << ec.message() << '\n';
    return kExitIoError;
  }
  const nlohmann::json m = {{"vsplan_output", "slurm"}, {"tasks", o.tasks}, {"suite", fs::absolute(o.suite_path).string()},
                            {"out", p->out.string()}};
  if (!WriteFileAtomically((p->work / kOutputMarker).string(), m.dump() + "\n", &error)) {
    err << "vsplan: " << OneLineMessage(error) << '\n';
    return kExitIoError;
  }
  return kExitOk;
}

// The lines both job scripts start with.
void WriteScriptHead(const SlurmOptions& o, const SlurmPaths& p, const std::vector<std::string>& extra,
                     const std::string& job_name, std::ostream& s) {
  s << "#!/bin/bash\n";
  s << "# Written by vsplan bench --slurm (docs/bench.md, \"On a Slurm cluster\"). Shared filesystem assumed:\n";
  s << "# every node sees " << p.work.string() << ", the suite and the vsplan binary at these paths.\n";
  s << "#SBATCH --job-name=" << job_name << "\n";
  s << "#SBATCH --time=" << o.time << "\n";
  if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << "\n";
  for (const auto& line : extra) s << line << "\n";
}

// array.sbatch: task i runs shard i of the suite, resuming a shard that was cut short.
std::string ArrayScript(const SlurmOptions& o, const SlurmPaths& p, const std::vector<std::string>& extra,
                        const std::string& name) {
  const std::string exe = SelfExe(), suite_abs = fs::absolute(o.suite_path).lexically_normal().string();
  std::ostringstream array;
  WriteScriptHead(o, p, extra, name, array);
  array << "#SBATCH --array=1-" << o.tasks << "\n";
  array << "#SBATCH --cpus-per-task=" << o.cpus_per_task << "\n";
  array << "#SBATCH --mem=" << o.mem << "\n";
  array << "#SBATCH --output=" << (p.logs / "task-%a.log").string() << "\n";
  array << "set -euo pipefail\n";
  array << "i=$SLURM_ARRAY_TASK_ID\n";
  array << "# --resume: a task that was cut short (time limit, preemption) continues where it stopped.\n";
  array << "exec " << Quote(exe) << " bench " << Quote(suite_abs) << " --out " << Quote(p.shards.string())
        << "/s$i --shard $i/" << o.tasks << " --jobs \"${SLURM_CPUS_PER_TASK:-" << o.cpus_per_task
        << "}\" --resume\n";
  return array.str();
}

// merge.sbatch: merges the shards into DIR.
std::string MergeScript(const SlurmOptions& o, const SlurmPaths& p, const std::vector<std::string>& extra,
                        const std::string& name) {
  std::ostringstream merge;
  WriteScriptHead(o, p, extra, name + "-merge", merge);
  merge << "#SBATCH --cpus-per-task=1\n";
  merge << "#SBATCH --mem=" << o.mem << "\n";
  merge << "#SBATCH --output=" << (p.logs / "merge.log").string() << "\n";
  merge << "set -euo pipefail\n";
  merge << "exec " << Quote(SelfExe()) << " bench merge --out " << Quote(p.out.string());
  for (int i = 1; i <= o.tasks; ++i) merge << " " << Quote((p.shards / ("s" + std::to_string(i))).string());
  merge << "\n";
  return merge.str();
}

std::string Show(const std::vector<std::string>& cmd) {
  std::string s;
  for (const auto& a : cmd) s += (s.empty() ? "" : " ") + a;
  return s;
}

// Runs sbatch --parsable; false (with the message on err) unless it printed a job id.
bool Submit(const std::vector<std::string>& cmd, std::string* job, std::ostream& err) {
  std::string so, se;
  const int rc = RunCapture(cmd, &so, &se);
  so = OneLineOf(so);
  const std::string id = so.substr(0, so.find(';'));  // --parsable: "JOBID" or "JOBID;CLUSTER"
  if (rc != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
    err << "vsplan: bench --slurm: `" << Show(cmd) << "` failed (exit " << rc << "): " << OneLineMessage(OneLineOf(se + " " + so))
        << '\n';
    return false;
  }
  *job = id;
  return true;
}

// Submits the array job for the shards `todo` (if any), then the merge job after it.
int SubmitJobs(const SlurmOptions& o, const SlurmPaths& p, const std::vector<int>& todo, const std::string& sbatch,
               const std::vector<std::string>& array_cmd, const std::string& merge_path, std::ostream& out,
               std::ostream& err) {
  std::string array_job, merge_job;
  if (!todo.empty() && !Submit(array_cmd, &array_job, err)) return kExitSubmitFailed;
  std::vector<std::string> merge_cmd = {sbatch, "--parsable"};
  if (!array_job.empty()) merge_cmd.push_back("--dependency=afterok:" + array_job);
  merge_cmd.push_back(merge_path);
  if (!Submit(merge_cmd, &merge_job, err)) {
    if (!array_job.empty()) err << "vsplan: bench --slurm: the array job " << array_job << " was submitted\n";
    return kExitSubmitFailed;
  }
  if (!array_job.empty()) {
    out << "slurm: array job " << array_job << " (tasks " << ArraySpec(todo, o.tasks) << " of " << o.tasks
        << "), logs " << (p.logs / "task-N.log").string() << '\n';
  }
  out << "slurm: merge job " << merge_job << (array_job.empty() ? "" : " (afterok:" + array_job + ")") << " -> "
      << p.out.string() << '\n';
  return kExitOk;
}

}  // namespace

int RunSlurm(const SlurmOptions& o, const Registry& registry, std::ostream& out, std::ostream& err) {
  std::vector<std::string> extra;
  if (const int rc = CheckResources(o, &extra, err); rc != kExitOk) return rc;
  // The suite is checked here, on the submitting machine, so that a bad suite fails now and not in 4 jobs.
  Suite suite;
  std::string error;
  if (!LoadSuite(o.suite_path, registry, &suite, &error)) {
    err << "vsplan: " << OneLineMessage(error) << '\n';
    return kExitBadInput;
  }
  SlurmPaths p;
  if (const int rc = PrepareWorkDir(o, &p, err); rc != kExitOk) return rc;
  const std::string name = "vsplan-" + suite.name;
  const std::string array_path = (p.work / "array.sbatch").string(), merge_path = (p.work / "merge.sbatch").string();
  if (!WriteFileAtomically(array_path, ArrayScript(o, p, extra, name), &error) ||
      !WriteFileAtomically(merge_path, MergeScript(o, p, extra, name), &error)) {
    err << "vsplan: " << OneLineMessage(error) << '\n';
    return kExitIoError;
  }
  const std::vector<int> todo = IncompleteShards(p.shards.string(), o.tasks);
  const char* env_sbatch = std::getenv("VSPLAN_SBATCH");
  const std::string sbatch = env_sbatch != nullptr && *env_sbatch ? env_sbatch : o.sbatch;
  const std::vector<std::string> array_cmd = {sbatch, "--parsable", "--array=" + ArraySpec(todo, o.tasks), array_path};
  out << "slurm: " << p.work.string() << ": " << todo.size() << " of " << o.tasks << " shards to run"
      << (todo.empty() ? " (all complete: the merge only)" : "") << '\n';
  if (o.dry_run) {
    if (!todo.empty()) out << "slurm: would run: " << Show(array_cmd) << '\n';
    out << "slurm: would run: " << sbatch << " --parsable" << (todo.empty() ? "" : " --dependency=afterok:ARRAY_JOB_ID")
        << " " << merge_path << '\n';
    return kExitOk;
  }
  return SubmitJobs(o, p, todo, sbatch, array_cmd, merge_path, out, err);
}

}  // namespace vsplan
