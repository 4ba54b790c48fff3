#include "sim/trace_synth.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "tools/base/error.h"
#include "tests/test_support.h"

namespace asmv::sim {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// Poses are computed in double precision from metre-scale values.
constexpr double kExact = 1e-12;

// A peg lifted from (0.3, 0, 0) to 0.1 m up, carried over (0, 0, 0.1) and lowered 0.05 m
// onto (0, 0, 0.05); grasped 0.02 m above its origin, gripper pointing down.
constexpr const char* kKeyframes = R"(version: 1
rate_hz: 90
seed: 7
noise: {tremor_mm: 1.0, release_offset_mm: 3.0, release_angle_deg: 2.0}
tasks:
  - part: peg
    grasp: {position: [0, 0, 0.02], rpy_deg: [180, 0, 0]}
    keyframes:
      - {t: 0.0, position: [0.3, 0, 0]}
      - {t: 1.0, position: [0.3, 0, 0.1]}
      - {t: 2.0, position: [0, 0, 0.1]}
      - {t: 2.5, position: [0, 0, 0.05]}
)";

KeyframeFile Load(const std::string& text = kKeyframes) {
  const std::string dir = testing::MakeTempDir();
  return LoadKeyframes(testing::WriteFile(dir + "/keyframes.yaml", text));
}

Eigen::Isometry3d Grasp() {
  return Eigen::Translation3d(0, 0, 0.02) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX());
}

KeyframeFile Noiseless() {
  KeyframeFile file = Load();
  file.noise = HandNoise{0, 0, 0};
  return file;
}

TEST(TraceSynthTest, NoiselessMotionPassesThroughTheKeyframes) {
  const Trace trace = SynthesizeTrace(Noiseless());
  ASSERT_EQ(trace.tasks.size(), 1u);
  const TraceTask& task = trace.tasks[0];
  // 2.5 s at 90 Hz: samples at k/90 for k = 0..224 (224/90 = 2.489 s), then 2.5 s exactly.
  ASSERT_EQ(task.samples.size(), 226u);
  EXPECT_EQ(task.grasp_sample, 0);
  EXPECT_EQ(task.release_sample, 225);
  EXPECT_EQ(task.samples.back().t_s, 2.5);
  const auto tcp = [](double x, double y, double z) {
    return Eigen::Isometry3d(Eigen::Translation3d(x, y, z)) * Grasp();
  };
  EXPECT_TRUE(task.samples[0].X_WG.isApprox(tcp(0.3, 0, 0), kExact));
  EXPECT_TRUE(task.samples[90].X_WG.isApprox(tcp(0.3, 0, 0.1), kExact));   // t = 1 s
  EXPECT_TRUE(task.samples[180].X_WG.isApprox(tcp(0, 0, 0.1), kExact));    // t = 2 s
  EXPECT_TRUE(task.samples[225].X_WG.isApprox(tcp(0, 0, 0.05), kExact));
  // Minimum jerk is half way at half time: t = 1.5 s is sample 135, x = 0.15.
  EXPECT_NEAR(task.samples[135].X_WG.translation().x(), 0.15, kExact);
  // and 10s^3 - 15s^4 + 6s^5 = 0.08 - 0.024 + 0.00192 = 0.05792 at s = 0.2 (t = 1.2 s,
  // sample 108): x = 0.3 - 0.3 * 0.05792.
  EXPECT_NEAR(task.samples[108].X_WG.translation().x(), 0.3 - 0.3 * 0.05792, kExact);
}

TEST(TraceSynthTest, NoiseIsLikeAHandAndBounded) {
  const KeyframeFile file = Load();
  const Trace clean = SynthesizeTrace(Noiseless());
  const Trace noisy = SynthesizeTrace(file);
  const auto& a = clean.tasks[0].samples;
  const auto& b = noisy.tasks[0].samples;
  ASSERT_EQ(a.size(), b.size());
  // The grasp is exact: the tremor rises from zero.
  EXPECT_TRUE(b[0].X_WG.isApprox(a[0].X_WG, kExact));
  double largest = 0;
  // Up to t = 2 s (sample 180) only tremor differs; the last motion also heads for the
  // release instead of the goal.
  for (size_t k = 0; k <= 180; ++k) {
    // Compared in the part frame (the TCP, 0.02 m away, also moves by the rotation).
    const Eigen::Isometry3d X_PP = (a[k].X_WG * Grasp().inverse()).inverse() * (b[k].X_WG * Grasp().inverse());
    largest = std::max(largest, X_PP.translation().cwiseAbs().maxCoeff());
  }
  // At most the amplitude per axis (each axis's weights add up to 1)...
  EXPECT_LE(largest, file.noise.tremor_m + kExact);
  // ...and visibly there: half a millimetre at least over two seconds of tremor.
  EXPECT_GT(largest, 0.5 * file.noise.tremor_m);
  // The release: short of the goal along the final approach (-z here) by 1.5 to 3 mm, turned
  // about it by at most 2 degrees.
  const Eigen::Isometry3d X_goal_release = (a.back().X_WG * Grasp().inverse()).inverse() * (b.back().X_WG * Grasp().inverse());
  const Eigen::Vector3d offset = X_goal_release.translation();  // in the goal frame = world axes
  EXPECT_NEAR(offset.x(), 0, kExact);
  EXPECT_NEAR(offset.y(), 0, kExact);
  EXPECT_GE(offset.z(), 0.5 * file.noise.release_offset_m - kExact);
  EXPECT_LE(offset.z(), file.noise.release_offset_m + kExact);
  const Eigen::AngleAxisd turn(X_goal_release.linear());
  EXPECT_LE(turn.angle(), file.noise.release_angle_rad + kExact);
  if (turn.angle() > 1e-9) {
    EXPECT_NEAR(std::abs(turn.axis().z()), 1.0, 1e-9);
  }
}

TEST(TraceSynthTest, SameSeedSameBytesOtherSeedOtherTrace) {
  const KeyframeFile file = Load();
  const std::string first = FormatTraceCsv(SynthesizeTrace(file).tasks[0]);
  EXPECT_EQ(first, FormatTraceCsv(SynthesizeTrace(file).tasks[0]));
  SynthOptions other;
  other.seed = 8;
  EXPECT_NE(first, FormatTraceCsv(SynthesizeTrace(file, other).tasks[0]));
  SynthOptions same;
  same.seed = 7;  // the file's own seed
  EXPECT_EQ(first, FormatTraceCsv(SynthesizeTrace(file, same).tasks[0]));
}

TEST(TraceSynthTest, RateOverride) {
  SynthOptions options;
  options.rate_hz = 30;
  // 2.5 s at 30 Hz: k/30 for k = 0..74, then 2.5 s.
  EXPECT_EQ(SynthesizeTrace(Noiseless(), options).tasks[0].samples.size(), 76u);
}

TEST(TraceSynthTest, BadKeyframeFilesAreNamed) {
  EXPECT_THAT([] { Load("version: 1\ntasks:\n  - part: peg\n    grasp: {position: [0, 0, 0]}\n    keyframes:\n      - {t: 0, position: [0, 0, 0]}\n"); },
              ThrowsMessage<Error>(AllOf(HasSubstr("keyframes.yaml:6:"), HasSubstr("at least 2 keyframes"))));
  EXPECT_THAT([] { Load("version: 1\ntasks:\n  - part: peg\n    grasp: {position: [0, 0, 0]}\n    keyframes:\n      - {t: 1, position: [0, 0, 0]}\n      - {t: 1, position: [0, 0, 1]}\n"); },
              ThrowsMessage<Error>(AllOf(HasSubstr("keyframes.yaml:7:"), HasSubstr("times must increase"))));
  EXPECT_THAT([] { Load("version: 1\nrate_Hz: 90\ntasks: []\n"); },
              ThrowsMessage<Error>(HasSubstr("did you mean 'rate_hz'")));
  EXPECT_THAT([] { Load("version: 1\nnoise: {tremor_mm: -1}\ntasks:\n  - part: peg\n"); },
              ThrowsMessage<Error>(HasSubstr("tremor_mm must be")));
  EXPECT_THAT([] { Load("version: 1\ntasks:\n  - part: peg\n    grasp: {position: [0, 0]}\n    keyframes: []\n"); },
              ThrowsMessage<Error>(AllOf(HasSubstr("keyframes.yaml:4:"), HasSubstr("[x, y, z]"))));
}

// A task's finger opening goes from the keyframes into its trace task unchanged; a bad one
// is refused with the file, line and column (line 5, its value at column 21).
TEST(TraceSynthTest, FingerOpeningGoesIntoTheTrace) {
  std::string text = kKeyframes;
  const std::string grasp_line = "    grasp: {position: [0, 0, 0.02], rpy_deg: [180, 0, 0]}\n";
  const auto with_opening = [&](const std::string& value) {
    std::string t = text;
    t.insert(t.find(grasp_line) + grasp_line.size(), "    finger_opening: " + value + "\n");
    return t;
  };
  const KeyframeFile file = Load(with_opening("0.034"));
  ASSERT_TRUE(file.tasks[0].finger_opening_m);
  EXPECT_EQ(*file.tasks[0].finger_opening_m, 0.034);
  const Trace trace = SynthesizeTrace(file);
  EXPECT_EQ(trace.tasks[0].finger_opening_m, 0.034);
  EXPECT_FALSE(SynthesizeTrace(Load()).tasks[0].finger_opening_m);  // closed, as before
  for (const char* bad : {"-1e-3", ".inf", "[0.03]"}) {
    EXPECT_THAT([&] { Load(with_opening(bad)); },
                ThrowsMessage<Error>(AllOf(HasSubstr("keyframes.yaml:8:21"), HasSubstr("finger"))))
        << bad;
  }
}

}  // namespace
}  // namespace asmv::sim
