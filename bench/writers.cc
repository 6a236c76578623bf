#include "bench/writers.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "bench/csv.h"
#include "core/text.h"

namespace vsplan {

namespace fs = std::filesystem;

namespace {

// errno is cleared when a file is opened (Opened), so that a failed write or close names its own reason.
bool Close(std::ofstream& f, const std::string& path, std::string* error) {
  f.close();
  if (!f) {
    const int e = errno;
    *error = path + ": write failed" + (e != 0 ? std::string(": ") + std::strerror(e) : std::string());
    return false;
  }
  return true;
}

bool Opened(const std::ofstream& f, const std::string& path, std::string* error) {
  if (!f) {
    const int e = errno;
    *error = path + ": cannot open for writing" + (e != 0 ? std::string(": ") + std::strerror(e) : std::string());
    return false;
  }
  errno = 0;
  return true;
}

bool WriteTextFile(const std::string& path, const std::string& text, std::string* error) {
  std::ofstream f(path, std::ios::binary);
  if (!Opened(f, path, error)) return false;
  f << text;
  return Close(f, path, error);
}

void PointHeader(std::ostream& os, int n, const char* prefix) {
  for (int j = 1; j <= n; ++j) os << ',' << prefix << "u" << j << "_px," << prefix << "v" << j << "_px";
}

}  // namespace

bool WriteTrajectoryCsv(const RunOutput& run, const RobotModel* robot, const std::string& path, std::string* error) {
  std::ofstream f(path);
  if (!Opened(f, path, error)) return false;
  const RunRecord& r = run.record;
  const int n = r.s_px.empty() ? 0 : static_cast<int>(r.s_px[0].size() / 2);
  f << "t_s";
  PointHeader(f, n, "");
  PointHeader(f, n, "ref_");
  f << ",tx_m,ty_m,tz_m,tux_rad,tuy_rad,tuz_rad,vx_mps,vy_mps,vz_mps,wx_radps,wy_radps,wz_radps";
  f << ",real_vx_mps,real_vy_mps,real_vz_mps,real_wx_radps,real_wy_radps,real_wz_radps";
  if (robot) {
    for (int i = 1; i <= 6; ++i) f << ",q" << i << "_norm";
  }
  f << '\n';
  // Each row is formatted into one string (shortest round-trip numbers, core/text.h) and written at once.
  std::string row;
  auto put = [&row](double v) {
    row += ',';
    AppendShortestNumber(v, &row);
  };
  for (size_t k = 0; k < r.t_s.size(); ++k) {
    row.clear();
    AppendShortestNumber(r.t_s[k], &row);
    for (int i = 0; i < 2 * n; ++i) put(r.s_px[k](i));
    for (int i = 0; i < 2 * n; ++i) put(r.s_ref_px[k](i));
    const Vector6d Y = PoseToY(r.desired_T_camera[k]);
    for (int i = 0; i < 6; ++i) put(Y(i));
    for (int i = 0; i < 6; ++i) put(r.twist[k](i));
    for (int i = 0; i < 6; ++i) put(r.twist_realised[k](i));
    if (robot) {
      const Joints qn = robot->Normalise(r.q[k]);
      for (int i = 0; i < 6; ++i) put(qn(i));
    }
    row += '\n';
    f << row;
  }
  return Close(f, path, error);
}

bool WritePlanCsv(const RunOutput& run, const RobotModel* robot, const std::string& path, std::string* error) {
  std::ofstream f(path);
  if (!Opened(f, path, error)) return false;
  const PlanResult& p = run.plan;
  const int n = p.image_px.empty() ? 0 : static_cast<int>(p.image_px[0].size() / 2);
  f << "k,tx_m,ty_m,tz_m,tux_rad,tuy_rad,tuz_rad";
  PointHeader(f, n, "");
  for (int j = 1; j <= n; ++j) f << ",Z" << j << "_m";
  const bool joints = robot && !p.joints.empty();
  if (joints) {
    for (int i = 1; i <= 6; ++i) f << ",q" << i << "_norm";
  }
  for (const char* name : {"Fa", "Fs", "Fq"}) {
    for (int i = 1; i <= 6; ++i) f << ',' << name << i;
  }
  f << '\n';
  // One row per planned sample; a planner that plans images only (image_line) leaves the pose columns empty.
  const size_t rows = std::max(p.poses_Y.size(), p.image_px.size());
  std::string row;
  // An empty cell for a missing value (NaN and the infinities too, as CsvNumber).
  auto put = [&row](bool have, double v) {
    row += ',';
    if (have) AppendShortestNumber(v, &row);
  };
  for (size_t k = 0; k < rows; ++k) {
    row = std::to_string(k);
    for (int i = 0; i < 6; ++i) put(k < p.poses_Y.size(), k < p.poses_Y.size() ? p.poses_Y[k](i) : 0.0);
    for (int i = 0; i < 2 * n; ++i) put(k < p.image_px.size(), k < p.image_px.size() ? p.image_px[k](i) : 0.0);
    for (int i = 0; i < n; ++i) put(k < p.depths.size(), k < p.depths.size() ? p.depths[k](i) : 0.0);
    if (joints && k < p.joints.size()) {
      const Joints qn = robot->Normalise(p.joints[k]);
      for (int i = 0; i < 6; ++i) put(true, qn(i));
    } else if (joints) {
      row += ",,,,,,";
    }
    for (const auto* F : {&p.force_attractive, &p.force_visibility, &p.force_joints}) {
      // A planner that computes no forces may leave them empty: 0 then (docs/cli.md).
      const Vector6d v = k < F->size() ? (*F)[k] : Vector6d::Zero();
      for (int i = 0; i < 6; ++i) put(true, v(i));
    }
    row += '\n';
    f << row;
  }
  return Close(f, path, error);
}

bool WriteCameraCsv(const Scenario& sc, const std::string& path, std::string* error) {
  std::ostringstream os;
  os << "camera,width_px,height_px,au_px,av_px,auv_px,u0_px,v0_px\n";
  for (const auto& [name, c] : {std::pair<const char*, const Camera*>{"true", &sc.camera_true},
                                std::pair<const char*, const Camera*>{"estimated", &sc.camera_estimated}}) {
    os << name << ',' << c->width_px << ',' << c->height_px << ',' << CsvNumber(c->au) << ',' << CsvNumber(c->av)
       << ',' << CsvNumber(c->auv) << ',' << CsvNumber(c->u0) << ',' << CsvNumber(c->v0) << '\n';
  }
  return WriteTextFile(path, os.str(), error);
}

bool WriteSummaryJson(const RunSummary& s, const std::string& path, std::string* error) {
  using Json = nlohmann::ordered_json;
  Json j = Json::object();
  j["scenario"] = s.scenario;
  j["planner"] = s.planner;
  j["options"] = s.options;
  j["message"] = s.message;
  for (const auto& kv : s.Columns()) {
    const std::string& v = kv.second;
    const MetricSpec* spec = FindMetricSpec(kv.first);
    if (spec != nullptr && std::string(spec->kind) == "status") {
      j[kv.first] = v;
    } else if (v.empty()) {
      j[kv.first] = nullptr;  // not defined for this run (docs/metrics.md)
    } else if (v.find_first_of(".eE") == std::string::npos) {
      j[kv.first] = std::strtoll(v.c_str(), nullptr, 10);
    } else {
      j[kv.first] = std::strtod(v.c_str(), nullptr);
    }
  }
  // Options of the scenario that the planner run did not take (a planner swap): listed, never silent.
  j["unused_keys"] = s.unused_keys;
  std::ofstream f(path, std::ios::binary);
  if (!Opened(f, path, error)) return false;
  // Invalid UTF-8 in a name (a scenario in another encoding) is written as U+FFFD: the file stays valid JSON.
  f << j.dump(2, ' ', false, Json::error_handler_t::replace) << '\n';
  return Close(f, path, error);
}

namespace {

// A fresh, unique sibling of `target` named NAME.TAG-PID-K (never an existing path: create_directory fails on
// one, and then the next K is tried), so that nothing of the user's is ever removed as "our temporary".
bool MakeUniqueSibling(const fs::path& target, const std::string& tag, fs::path* out, std::string* error) {
  std::error_code ec;
  for (int k = 0; k < 1000; ++k) {
    const fs::path p = target.parent_path() /
                       (target.filename().string() + "." + tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(k));
    if (fs::create_directory(p, ec)) {
      *out = p;
      return true;
    }
    if (ec) {
      *error = p.string() + ": cannot create: " + ec.message();
      return false;
    }
  }
  *error = target.string() + ": cannot find a free temporary name beside it";
  return false;
}

}  // namespace

bool WriteFolderAtomically(const std::string& dir, OutputKind kind,
                           const std::function<bool(const std::string&, std::string*)>& write, std::string* error,
                           bool* refused) {
  return WriteFolderAtomically(dir, kind, write, error, refused, kind);
}

bool WriteFolderAtomically(const std::string& dir, OutputKind kind,
                           const std::function<bool(const std::string&, std::string*)>& write, std::string* error,
                           bool* refused, OutputKind replace_kind) {
  if (refused != nullptr) *refused = false;
  // Nothing is moved unless `dir` may be replaced: absent, empty, or a previous vsplan output of this kind. The
  // folder written is the one checked (ResolveOutputPath: `nothere/..` is the current folder, refused).
  std::string resolved;
  if (!CheckOutputTarget(dir, replace_kind, error, &resolved)) {
    if (refused != nullptr) *refused = true;
    return false;
  }
  std::error_code ec;
  const fs::path target(resolved);
  const fs::path parent = target.parent_path();
  fs::create_directories(parent, ec);
  if (ec) {
    *error = parent.string() + ": cannot create: " + ec.message();
    return false;
  }
  fs::path tmp;
  if (!MakeUniqueSibling(target, "tmp", &tmp, error)) return false;
  if (!write(tmp.string(), error) ||
      !WriteTextFile(tmp.string() + "/" + kOutputMarker, MarkerText(kind), error)) {
    fs::remove_all(tmp, ec);
    return false;
  }
  const bool existed = fs::exists(target, ec);
  fs::path old;
  if (existed) {
    // The check again, just before the move (the folder may have changed while we computed).
    if (!CheckOutputTarget(resolved, replace_kind, error)) {
      if (refused != nullptr) *refused = true;
      fs::remove_all(tmp, ec);
      return false;
    }
    if (!MakeUniqueSibling(target, "old", &old, error)) {
      fs::remove_all(tmp, ec);
      return false;
    }
    fs::rename(target, old, ec);  // onto the empty folder just made
    if (ec) {
      *error = target.string() + ": cannot replace: " + ec.message();
      fs::remove(old, ec);
      fs::remove_all(tmp, ec);
      return false;
    }
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    *error = target.string() + ": cannot write: " + ec.message();
    fs::remove_all(tmp, ec);
    if (existed) fs::rename(old, target, ec);
    return false;
  }
  if (existed) fs::remove_all(old, ec);
  return true;
}

}  // namespace vsplan
