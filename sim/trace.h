#pragma once
// Teaching traces: the taught tasks in order, each the hand (TCP) pose sampled over time,
// with the samples where the part was grasped and released. Format: docs/formats.md,
// "Trace and keyframe files".

#include <Eigen/Geometry>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace asmv::sim {

/// One tracker sample: the TCP frame G in the world W at a time.
struct TraceSample {
  double t_s = 0;
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
};

/// One taught task: a part picked at `grasp_sample` and released at `release_sample`.
struct TraceTask {
  std::string part;
  std::string samples_file;  ///< CSV file name as written in the trace (relative to it)
  std::vector<TraceSample> samples;  ///< times strictly increasing
  int grasp_sample = 0;
  int release_sample = 0;  ///< grasp_sample <= release_sample < samples.size()
  /// Distance between the finger pads from grasp to release, metres (the fingers open across
  /// the part); absent: the fingers closed, as a hand on a tracker records no opening.
  std::optional<double> finger_opening_m;
};

/// A whole teaching trace, tasks in taught order.
struct Trace {
  std::string path;  ///< the trace.yaml it was read from ("" when made in memory)
  std::vector<TraceTask> tasks;
};

/// Checks applied when reading a trace.
struct TraceLoadOptions {
  /// Part ids the trace may name (empty: any). A task naming another part is an error.
  std::vector<std::string> known_parts;
  /// A quaternion whose length differs from 1 by more than this is an error (a sample
  /// written with 9 significant digits is within 1e-8; anything far off is corrupt).
  double quaternion_norm_tolerance = 1e-3;
  /// The widest finger opening a task may give, metres (the scene robot's gripper_opening);
  /// absent: any finite opening >= 0.
  std::optional<double> max_finger_opening_m;
};

/// Reads trace.yaml and its CSV files (paths relative to the YAML file). Throws asmv::Error
/// naming the file and line (YAML line:column, CSV line) for: unknown keys or parts, a
/// missing or unreadable CSV, a wrong header, a row without 8 numbers, a NaN or infinite
/// value, time not strictly increasing, a quaternion far from unit length, grasp or
/// release sample out of range or in the wrong order, a finger opening that is not a finite
/// number >= 0 or is wider than `max_finger_opening_m`, a part taught twice, a CSV whose size
/// or fingerprint differs from the one the trace records (`samples_bytes`, `samples_fnv1a`,
/// checked when present: a CSV of another run or changed since).
Trace LoadTrace(const std::string& path, const TraceLoadOptions& options = {});

/// The text of the CSV of `task`: header `t,x,y,z,qw,qx,qy,qz`, one sample per line, every
/// number in the shortest form that reads back to the same double.
std::string FormatTraceCsv(const TraceTask& task);
/// The text of trace.yaml for `trace` (CSV names from each task's samples_file), recording
/// the size and FNV-1a fingerprint of each CSV as FormatTraceCsv writes it.
std::string FormatTraceYaml(const Trace& trace);

}  // namespace asmv::sim
