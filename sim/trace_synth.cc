#include "sim/trace_synth.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <random>
#include <set>

#include "sim/trace_internal.h"
#include "tools/base/constants.h"
#include "tools/base/error.h"
#include "tools/base/number_format.h"
#include "tools/base/yaml_input.h"

namespace asmv::sim {
namespace {

// Rotational tremor: the translational amplitude seen at this lever arm (wrist to
// fingertips), so that 1 mm of tremor turns the part by about 0.2 degrees.
constexpr double kTremorLeverM = 0.25;
// Physiological and intention tremor of a hand lies roughly in 3 to 12 Hz.
constexpr double kTremorMinHz = 3.0;
constexpr double kTremorMaxHz = 12.0;
constexpr int kTremorComponents = 3;

// Uniform in [0, 1) from 53 random bits: the same numbers with every standard library
// (std::uniform_real_distribution is implementation-defined).
double Uniform(std::mt19937_64& generator) {
  return static_cast<double>(generator() >> 11) * 0x1.0p-53;
}
double Uniform(std::mt19937_64& generator, double lo, double hi) {
  return lo + (hi - lo) * Uniform(generator);
}

// Minimum-jerk profile on [0, 1].
double MinimumJerk(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10 - 15 * s + 6 * s * s);
}

Eigen::Matrix3d RollPitchYaw(const Eigen::Vector3d& rpy_rad) {
  return (Eigen::AngleAxisd(rpy_rad.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy_rad.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy_rad.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d ReadVector(const YamlFile& file, const YAML::Node& node, const char* what) {
  if (!node.IsSequence() || node.size() != 3) file.Fail(node, std::string("expected ") + what + " as [x, y, z]");
  Eigen::Vector3d v;
  for (int k = 0; k < 3; ++k) {
    v[k] = file.As<double>(node[k], "a number");
    if (!std::isfinite(v[k])) file.Fail(node[k], "expected a finite number");
  }
  return v;
}

// {position: [x, y, z] (metres), rpy_deg: [roll, pitch, yaw] (degrees, fixed axes x, y, z)}.
Eigen::Isometry3d ReadPose(const YamlFile& file, const YAML::Node& node,
                           std::initializer_list<std::string_view> keys) {
  file.RejectUnknownKeys(node, keys);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = ReadVector(file, file.Required(node, "position"), "position (metres)");
  if (node["rpy_deg"]) X.linear() = RollPitchYaw(ReadVector(file, node["rpy_deg"], "rpy_deg") * kRadPerDeg);
  return X;
}

double ReadNonNegative(const YamlFile& file, const YAML::Node& node, const char* what) {
  const double value = file.As<double>(node, "a number");
  if (!(value >= 0) || !std::isfinite(value)) file.Fail(node, std::string(what) + " must be a finite number >= 0");
  return value;
}

// One smooth random oscillation per axis: translation x, y, z then rotation x, y, z.
struct Tremor {
  struct Component {
    double frequency_hz, phase, weight;
  };
  std::array<std::array<Component, kTremorComponents>, 6> axes;

  explicit Tremor(std::mt19937_64& generator) {
    for (auto& axis : axes) {
      double total = 0;
      for (Component& c : axis) {
        c.frequency_hz = Uniform(generator, kTremorMinHz, kTremorMaxHz);
        c.phase = Uniform(generator, 0, 2 * kPi);
        c.weight = Uniform(generator, 0.5, 1.0);
        total += c.weight;
      }
      for (Component& c : axis) c.weight /= total;  // peak at most 1 per axis
    }
  }
  double Value(int axis, double t) const {
    double sum = 0;
    for (const Component& c : axes[axis]) sum += c.weight * std::sin(2 * kPi * c.frequency_hz * t + c.phase);
    return sum;
  }
};

Eigen::Isometry3d InterpolatePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double s) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(a.linear()).slerp(s, Eigen::Quaterniond(b.linear())).toRotationMatrix();
  X.translation() = a.translation() + s * (b.translation() - a.translation());
  return X;
}

TraceTask SynthesizeTask(const KeyframeTask& task, double rate_hz, const HandNoise& noise,
                         std::mt19937_64& generator, const std::string& csv_name) {
  std::vector<Keyframe> keys = task.keyframes;
  const size_t n = keys.size();
  // Draw every random number in a fixed order, whether or not its amplitude is zero, so
  // that changing one amplitude leaves the others' draws alone.
  const Tremor tremor(generator);
  const double release_distance = noise.release_offset_m * Uniform(generator, 0.5, 1.0);
  const double release_turn = noise.release_angle_rad * Uniform(generator, -1.0, 1.0);

  // The release: the goal moved back along the final approach and turned about it.
  Eigen::Vector3d approach = keys[n - 1].X_WP.translation() - keys[n - 2].X_WP.translation();
  approach = approach.norm() > 1e-9 ? approach.normalized() : Eigen::Vector3d(0, 0, -1);
  Eigen::Isometry3d& goal = keys[n - 1].X_WP;
  goal.translation() -= release_distance * approach;
  goal.linear() = Eigen::AngleAxisd(release_turn, approach).toRotationMatrix() * goal.linear();

  const double t_begin = keys.front().t_s, t_end = keys.back().t_s;
  std::vector<double> times;
  for (int k = 0;; ++k) {
    const double t = t_begin + k / rate_hz;
    if (t > t_end - 0.25 / rate_hz) break;
    times.push_back(t);
  }
  times.push_back(t_end);

  TraceTask out;
  out.part = task.part;
  out.samples_file = csv_name;
  size_t segment = 0;
  for (double t : times) {
    while (segment + 2 < n && t > keys[segment + 1].t_s) ++segment;
    const Keyframe& a = keys[segment];
    const Keyframe& b = keys[segment + 1];
    Eigen::Isometry3d X_WP = InterpolatePose(a.X_WP, b.X_WP, MinimumJerk((t - a.t_s) / (b.t_s - a.t_s)));
    // Tremor envelope: rises over the first motion, fades out over the one before the
    // last, none in the last (the fitting motion; a task of one motion has no tremor).
    const double rise = MinimumJerk((t - keys[0].t_s) / (keys[1].t_s - keys[0].t_s));
    const double fade = n < 3 ? 0.0 : MinimumJerk((keys[n - 2].t_s - t) / (keys[n - 2].t_s - keys[n - 3].t_s));
    const double envelope = std::min(rise, fade);
    const Eigen::Vector3d dp(tremor.Value(0, t), tremor.Value(1, t), tremor.Value(2, t));
    const Eigen::Vector3d dr(tremor.Value(3, t), tremor.Value(4, t), tremor.Value(5, t));
    X_WP.translation() += envelope * noise.tremor_m * dp;
    const Eigen::Vector3d rotation = envelope * (noise.tremor_m / kTremorLeverM) * dr;
    if (rotation.norm() > 0) {
      X_WP.linear() = Eigen::AngleAxisd(rotation.norm(), rotation.normalized()).toRotationMatrix() * X_WP.linear();
    }
    TraceSample sample;
    sample.t_s = t;
    sample.X_WG = X_WP * task.X_PG;
    out.samples.push_back(sample);
  }
  out.finger_opening_m = task.finger_opening_m;
  out.grasp_sample = 0;
  out.release_sample = static_cast<int>(out.samples.size()) - 1;
  return out;
}

}  // namespace

namespace {
KeyframeFile KeyframesFromYaml(const YamlFile& file, const std::string& path);
}  // namespace

KeyframeFile LoadKeyframes(const std::string& path) {
  return KeyframesFromYaml(YamlFile::Load(path), path);
}

KeyframeFile ParseKeyframes(std::string_view text, const std::string& path) {
  return KeyframesFromYaml(YamlFile::Parse(text, path), path);
}

namespace {
KeyframeFile KeyframesFromYaml(const YamlFile& file, const std::string& path) {
  const YAML::Node& root = file.root();
  file.RejectUnknownKeys(root, {"version", "rate_hz", "seed", "noise", "tasks"});
  KeyframeFile result;
  result.path = path;
  const int version = file.As<int>(file.Required(root, "version"), "an integer version");
  if (version != 1) file.Fail(root["version"], "unsupported keyframe file version " + std::to_string(version) + " (expected 1)");
  if (root["rate_hz"]) {
    result.rate_hz = file.As<double>(root["rate_hz"], "a rate in Hz");
    if (!(result.rate_hz > 0) || !std::isfinite(result.rate_hz)) file.Fail(root["rate_hz"], "rate_hz must be positive");
  }
  if (root["seed"]) result.seed = file.As<std::uint64_t>(root["seed"], "a non-negative integer seed");
  if (const YAML::Node noise = root["noise"]) {
    file.RejectUnknownKeys(noise, {"tremor_mm", "release_offset_mm", "release_angle_deg"});
    if (noise["tremor_mm"]) result.noise.tremor_m = ReadNonNegative(file, noise["tremor_mm"], "tremor_mm") / 1000;
    if (noise["release_offset_mm"]) result.noise.release_offset_m = ReadNonNegative(file, noise["release_offset_mm"], "release_offset_mm") / 1000;
    if (noise["release_angle_deg"]) result.noise.release_angle_rad = ReadNonNegative(file, noise["release_angle_deg"], "release_angle_deg") * kRadPerDeg;
  }
  const YAML::Node tasks = file.Required(root, "tasks");
  if (!tasks.IsSequence() || tasks.size() == 0) file.Fail(tasks, "expected a non-empty list of tasks");
  std::set<std::string> seen;
  for (const YAML::Node& node : tasks) {
    file.RejectUnknownKeys(node, {"part", "grasp", "finger_opening", "keyframes"});
    KeyframeTask task;
    const YAML::Node part = file.Required(node, "part");
    task.part = file.As<std::string>(part, "a part id");
    if (!seen.insert(task.part).second) file.Fail(part, "part '" + task.part + "' is listed twice");
    task.X_PG = ReadPose(file, file.Required(node, "grasp"), {"position", "rpy_deg"});
    if (const YAML::Node opening = node["finger_opening"]) {
      task.finger_opening_m = internal::ReadFingerOpening(file, opening, std::nullopt);
    }
    const YAML::Node keyframes = file.Required(node, "keyframes");
    if (!keyframes.IsSequence() || keyframes.size() < 2) {
      file.Fail(keyframes, "expected at least 2 keyframes (the pick and the goal)");
    }
    for (const YAML::Node& k : keyframes) {
      Keyframe keyframe;
      keyframe.X_WP = ReadPose(file, k, {"t", "position", "rpy_deg"});
      const YAML::Node t = file.Required(k, "t");
      keyframe.t_s = file.As<double>(t, "a time in seconds");
      if (!std::isfinite(keyframe.t_s)) file.Fail(t, "expected a finite time");
      if (!task.keyframes.empty() && !(keyframe.t_s > task.keyframes.back().t_s)) {
        file.Fail(t, "keyframe times must increase");
      }
      task.keyframes.push_back(keyframe);
    }
    result.tasks.push_back(std::move(task));
  }
  return result;
}
}  // namespace

Trace SynthesizeTrace(const KeyframeFile& keyframes, const SynthOptions& options) {
  const double rate_hz = options.rate_hz.value_or(keyframes.rate_hz);
  if (!(rate_hz > 0) || !std::isfinite(rate_hz)) throw Error("trace synthesis: rate must be positive");
  double samples = 0;  // counted in doubles: a huge rate or time must not overflow
  for (const KeyframeTask& task : keyframes.tasks) {
    samples += (task.keyframes.back().t_s - task.keyframes.front().t_s) * rate_hz + 2;
  }
  if (samples > options.max_samples) {
    throw Error(keyframes.path + ": the trace would have " + Significant(samples, 3) +
                " samples at " + Significant(rate_hz, 6) + " Hz, more than the " +
                Significant(options.max_samples, 6) +
                " allowed (check the rate and the keyframe times, or raise --max-samples)");
  }
  std::mt19937_64 generator(options.seed.value_or(keyframes.seed));
  Trace trace;
  for (const KeyframeTask& task : keyframes.tasks) {
    ASMV_CHECK(task.keyframes.size() >= 2);
    trace.tasks.push_back(SynthesizeTask(task, rate_hz, keyframes.noise, generator,
                                         options.csv_prefix + task.part + ".csv"));
  }
  return trace;
}

std::vector<std::pair<std::string, std::string>> SynthesizedTraceFiles(
    const KeyframeFile& keyframes, SynthOptions options, const std::string& trace_path) {
  const std::filesystem::path output(trace_path);
  options.csv_prefix = output.stem().string() + "_";
  const Trace trace = SynthesizeTrace(keyframes, options);
  std::vector<std::pair<std::string, std::string>> files;
  for (const TraceTask& task : trace.tasks) {
    files.emplace_back((output.parent_path() / task.samples_file).string(), FormatTraceCsv(task));
  }
  files.emplace_back(trace_path, FormatTraceYaml(trace));
  return files;
}

}  // namespace asmv::sim
