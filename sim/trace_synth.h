#pragma once
// Making teaching traces from keyframes, the way a hand on a tracker would record them:
// smooth point-to-point motions between the keyframes, sampled at the tracker's rate, with
// seeded noise (tremor along the way, a release a little off the goal). Keyframe format:
// docs/formats.md, "Trace and keyframe files".

#include <Eigen/Geometry>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sim/trace.h"
#include "tools/base/constants.h"

namespace asmv::sim {

/// A pose of the part frame P in the world at a time.
struct Keyframe {
  double t_s = 0;
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
};

/// The keyframes of one task: the first is the pick (the part's start pose, grasped there),
/// the last the goal (the assembled pose, released there).
struct KeyframeTask {
  std::string part;
  Eigen::Isometry3d X_PG = Eigen::Isometry3d::Identity();  ///< TCP frame G in the part frame
  std::vector<Keyframe> keyframes;                         ///< at least 2, times increasing
  /// Distance between the finger pads while the part is held, metres; absent: the fingers
  /// closed. The trace's task carries it (TraceTask::finger_opening_m).
  std::optional<double> finger_opening_m;
};

/// Hand noise. Zero everywhere gives the exact keyframe motion.
struct HandNoise {
  /// Amplitude of the tremor (a sum of 3 to 12 Hz oscillations per axis), metres. Tremor
  /// rises over the first motion, fades out over the one before the last and is absent in
  /// the last (the careful fitting motion), so that the grasp and the insertion follow the
  /// taught path. A task of a single motion has none.
  double tremor_m = 1e-3;
  /// The release stops short of the goal by up to this distance, back along the final
  /// approach direction, metres (at least half of it).
  double release_offset_m = 3e-3;
  /// The part is released turned by up to this angle about the final approach direction,
  /// radians.
  double release_angle_rad = 2.0 * kPi / 180.0;
};

/// A keyframe file.
struct KeyframeFile {
  std::string path;
  double rate_hz = 90;   ///< tracker sample rate
  std::uint64_t seed = 1;
  HandNoise noise;
  std::vector<KeyframeTask> tasks;  ///< in taught order
};

/// Reads a keyframe file. Throws asmv::Error with file:line:column for unknown keys, a
/// missing task field, fewer than 2 keyframes, times not increasing, a non-positive rate, a
/// negative noise amplitude, a finger opening that is not a finite number >= 0, a part
/// listed twice.
KeyframeFile LoadKeyframes(const std::string& path);
/// A keyframe file's `text`, read as LoadKeyframes reads the file at `path` (which names it
/// in messages and is the result's path).
KeyframeFile ParseKeyframes(std::string_view text, const std::string& path);

/// Command-line overrides of the file's settings.
struct SynthOptions {
  std::optional<std::uint64_t> seed;
  std::optional<double> rate_hz;
  /// CSV names: `<csv_prefix><part>.csv`.
  std::string csv_prefix = "trace_";
  /// The most samples the whole trace may have (a 64-byte pose each): 10^6 is three hours
  /// at 90 Hz. A larger trace is refused before anything is allocated.
  double max_samples = 1e6;
};

/// The trace of `keyframes`: per task, samples every 1/rate seconds from the first keyframe
/// time to the last (the last exactly at the goal time), TCP poses X_WG = X_WP(t) * X_PG
/// with noise; grasp at sample 0, release at the last sample. Motion between keyframes is
/// minimum-jerk (position and rotation angle follow 10s^3 - 15s^4 + 6s^5), so it starts
/// and stops smoothly at each keyframe; each task's finger opening as its keyframes give it.
/// The same keyframes, seed and rate give the same
/// trace, to the bit. Throws asmv::Error naming the keyframe file when the trace would have
/// more than `options.max_samples` samples.
Trace SynthesizeTrace(const KeyframeFile& keyframes, const SynthOptions& options = {});

/// The files of the trace of `keyframes` to be written at `trace_path`, as (path, bytes): its
/// CSVs beside it, named after it (trace.yaml -> trace_<part>.csv; `options.csv_prefix` is
/// replaced by that), then the YAML that points at them, last, so that WriteFilesAtomically
/// leaves an earlier trace and its CSVs as they were when it fails. Throws as SynthesizeTrace.
std::vector<std::pair<std::string, std::string>> SynthesizedTraceFiles(
    const KeyframeFile& keyframes, SynthOptions options, const std::string& trace_path);

}  // namespace asmv::sim
