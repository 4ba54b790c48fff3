#include "sim/trace.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>
#include <string_view>

#include "sim/trace_internal.h"
#include "tools/base/error.h"
#include "tools/base/file_read.h"
#include "tools/base/fnv1a.h"
#include "tools/base/number_format.h"
#include "tools/base/yaml_input.h"

namespace asmv::sim {
namespace {

constexpr const char* kCsvHeader = "t,x,y,z,qw,qx,qy,qz";

// 64-bit FNV-1a of `bytes`, as 16 lowercase hex digits: the fingerprint a trace records of
// each CSV (it detects a CSV of another run, not a forgery).
std::string Fingerprint(std::string_view bytes) {
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx",
                static_cast<unsigned long long>(Fnv1a().Add(bytes).value()));
  return hex;
}

std::string ReadBytes(const std::string& path) {
  std::optional<std::string> bytes = ReadFileBytes(path);
  if (!bytes) throw Error(path + ": cannot open trace samples file");
  return std::move(*bytes);
}

std::vector<TraceSample> ReadCsv(const std::string& path, const std::string& bytes,
                                 double quaternion_tolerance) {
  std::istringstream in(bytes);
  std::vector<TraceSample> samples;
  std::string line;
  int line_number = 0;
  const auto fail = [&](const std::string& message) {
    throw Error(path + ":" + std::to_string(line_number) + ": " + message);
  };
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_number == 1) {
      if (line != kCsvHeader) fail(std::string("expected the header '") + kCsvHeader + "'");
      continue;
    }
    if (line.empty()) continue;
    // Fields first, then each field whole as a number, so a message counts what is there.
    std::vector<std::string_view> fields;
    for (size_t begin = 0;;) {
      const size_t comma = line.find(',', begin);
      fields.emplace_back(line.data() + begin, (comma == std::string::npos ? line.size() : comma) - begin);
      if (comma == std::string::npos) break;
      begin = comma + 1;
    }
    if (fields.size() != 8) {
      fail("expected 8 comma-separated numbers (t,x,y,z,qw,qx,qy,qz), got " +
           std::to_string(fields.size()) + " fields");
    }
    double v[8];
    for (int k = 0; k < 8; ++k) {
      std::string_view field = fields[k];
      while (!field.empty() && field.front() == ' ') field.remove_prefix(1);
      while (!field.empty() && field.back() == ' ') field.remove_suffix(1);
      // from_chars reads "nan" and "inf" too; those are rejected below with a clear message.
      const auto parsed = std::from_chars(field.data(), field.data() + field.size(), v[k]);
      if (field.empty() || parsed.ec != std::errc() || parsed.ptr != field.data() + field.size()) {
        fail("value " + std::to_string(k + 1) + " ('" + std::string(field) + "') is not a number");
      }
    }
    for (int k = 0; k < 8; ++k) {
      if (!std::isfinite(v[k])) fail(std::string("value ") + std::to_string(k + 1) + " is not finite");
    }
    if (!samples.empty() && !(v[0] > samples.back().t_s)) {
      fail("time " + Shortest(v[0]) + " s is not after the previous sample's " +
           Shortest(samples.back().t_s) + " s (times must increase)");
    }
    const Eigen::Quaterniond q(v[4], v[5], v[6], v[7]);
    if (std::abs(q.norm() - 1) > quaternion_tolerance) {
      fail("quaternion (qw,qx,qy,qz) has length " + Shortest(q.norm()) + ", expected 1");
    }
    TraceSample sample;
    sample.t_s = v[0];
    sample.X_WG.linear() = q.normalized().toRotationMatrix();
    sample.X_WG.translation() = Eigen::Vector3d(v[1], v[2], v[3]);
    samples.push_back(sample);
  }
  if (line_number == 0) fail("empty file (expected the header '" + std::string(kCsvHeader) + "')");
  if (samples.empty()) fail("no samples");
  return samples;
}

}  // namespace

namespace internal {

double ReadFingerOpening(const YamlFile& file, const YAML::Node& node,
                         std::optional<double> max_opening_m) {
  const double opening = file.As<double>(node, "a finger opening in metres");
  if (!(opening >= 0) || !std::isfinite(opening)) {
    file.Fail(node, "finger_opening must be a finite distance >= 0 (metres between the pads)");
  }
  if (max_opening_m && opening > *max_opening_m) {
    file.Fail(node, "finger_opening " + Shortest(opening) +
                        " m is wider than the gripper opens (gripper_opening " +
                        Shortest(*max_opening_m) + " m)");
  }
  return opening;
}

}  // namespace internal

Trace LoadTrace(const std::string& path, const TraceLoadOptions& options) {
  const YamlFile file = YamlFile::Load(path);
  const YAML::Node& root = file.root();
  file.RejectUnknownKeys(root, {"version", "tasks"});
  const int version = file.As<int>(file.Required(root, "version"), "an integer version");
  if (version != 1) file.Fail(root["version"], "unsupported trace version " + std::to_string(version) + " (expected 1)");
  const YAML::Node tasks = file.Required(root, "tasks");
  if (!tasks.IsSequence() || tasks.size() == 0) file.Fail(tasks, "expected a non-empty list of tasks");

  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  Trace trace;
  trace.path = path;
  std::set<std::string> seen;
  for (const YAML::Node& node : tasks) {
    file.RejectUnknownKeys(node, {"part", "samples", "samples_bytes", "samples_fnv1a",
                                  "grasp_sample", "release_sample", "finger_opening"});
    TraceTask task;
    const YAML::Node part = file.Required(node, "part");
    task.part = file.As<std::string>(part, "a part id");
    if (!options.known_parts.empty()) {
      bool known = false;
      for (const std::string& id : options.known_parts) known = known || id == task.part;
      if (!known) {
        std::string list;
        for (const std::string& id : options.known_parts) list += (list.empty() ? "" : ", ") + id;
        file.Fail(part, "unknown part '" + task.part + "' (the scene has: " + list + ")");
      }
    }
    if (!seen.insert(task.part).second) file.Fail(part, "part '" + task.part + "' is taught twice");
    const YAML::Node samples = file.Required(node, "samples");
    task.samples_file = file.As<std::string>(samples, "a CSV file name");
    const std::string csv_path = (folder / task.samples_file).string();
    const std::string csv = ReadBytes(csv_path);
    // The record of the CSV the trace was written with: a CSV of another run (a write cut
    // short between files) or changed since is refused before it is read.
    const std::string not_this_csv =
        ": it is not the CSV this trace was written with (to replay a CSV edited since, remove "
        "samples_bytes and samples_fnv1a from the trace)";
    if (const YAML::Node size = node["samples_bytes"]) {
      const auto recorded = file.As<std::uint64_t>(size, "a size in bytes");
      if (recorded != csv.size()) {
        file.Fail(size, task.samples_file + " has " + std::to_string(csv.size()) +
                            " bytes, the trace records " + std::to_string(recorded) +
                            not_this_csv);
      }
    }
    if (const YAML::Node hash = node["samples_fnv1a"]) {
      const std::string recorded = file.As<std::string>(hash, "16 hex digits");
      if (recorded != Fingerprint(csv)) {
        file.Fail(hash, task.samples_file + " has FNV-1a fingerprint " + Fingerprint(csv) +
                            ", the trace records " + recorded + not_this_csv);
      }
    }
    task.samples = ReadCsv(csv_path, csv, options.quaternion_norm_tolerance);
    const YAML::Node grasp = file.Required(node, "grasp_sample");
    const YAML::Node release = file.Required(node, "release_sample");
    task.grasp_sample = file.As<int>(grasp, "a sample index");
    task.release_sample = file.As<int>(release, "a sample index");
    const int count = static_cast<int>(task.samples.size());
    if (task.grasp_sample < 0 || task.grasp_sample >= count) {
      file.Fail(grasp, "grasp_sample " + std::to_string(task.grasp_sample) + " is outside 0.." +
                           std::to_string(count - 1) + " (" + task.samples_file + " has " +
                           std::to_string(count) + " samples)");
    }
    if (task.release_sample < task.grasp_sample || task.release_sample >= count) {
      file.Fail(release, "release_sample " + std::to_string(task.release_sample) + " must lie in " +
                             std::to_string(task.grasp_sample) + ".." + std::to_string(count - 1) +
                             " (after the grasp, within " + task.samples_file + ")");
    }
    if (const YAML::Node opening = node["finger_opening"]) {
      task.finger_opening_m =
          internal::ReadFingerOpening(file, opening, options.max_finger_opening_m);
    }
    trace.tasks.push_back(std::move(task));
  }
  return trace;
}

std::string FormatTraceCsv(const TraceTask& task) {
  std::string text = std::string(kCsvHeader) + "\n";
  for (const TraceSample& s : task.samples) {
    const Eigen::Quaterniond q(s.X_WG.linear());
    const Eigen::Vector3d p = s.X_WG.translation();
    for (double value : {s.t_s, p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()}) {
      text += Shortest(value + 0.0) + ",";  // + 0.0 turns -0 into 0
    }
    text.back() = '\n';
  }
  return text;
}

std::string FormatTraceYaml(const Trace& trace) {
  std::ostringstream out;
  out << "# Teaching trace: TCP poses in the world (metres, seconds), one CSV per task.\n";
  out << "version: 1\ntasks:\n";
  for (const TraceTask& task : trace.tasks) {
    const std::string csv = FormatTraceCsv(task);
    out << "  - part: " << task.part << "\n"
        << "    samples: " << task.samples_file << "\n"
        << "    samples_bytes: " << csv.size() << "\n"
        << "    samples_fnv1a: \"" << Fingerprint(csv) << "\"\n"
        << "    grasp_sample: " << task.grasp_sample << "\n"
        << "    release_sample: " << task.release_sample << "\n";
    if (task.finger_opening_m)
      out << "    finger_opening: " << Shortest(*task.finger_opening_m) << "\n";
  }
  return out.str();
}

}  // namespace asmv::sim
