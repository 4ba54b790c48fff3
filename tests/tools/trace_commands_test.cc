// asmv trace synth, end to end through the command line.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "sim/trace.h"
#include "tests/test_support.h"

namespace asmv {
namespace {

using ::testing::HasSubstr;
using testing::MakeTempDir;
using testing::RunAsmv;
using testing::WriteFile;

constexpr const char* kKeyframes = R"(version: 1
rate_hz: 90
seed: 3
tasks:
  - part: block
    grasp: {position: [0, 0, 0.03], rpy_deg: [180, 0, 0]}
    keyframes:
      - {t: 0.0, position: [0.3, 0, 0]}
      - {t: 1.0, position: [0.3, 0, 0.1]}
      - {t: 2.0, position: [0, 0, 0]}
  - part: pin
    grasp: {position: [0, 0, 0.01], rpy_deg: [180, 0, 0]}
    keyframes:
      - {t: 0.0, position: [0.3, 0.1, 0]}
      - {t: 1.5, position: [0, 0, 0.05]}
)";

std::string Read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(TraceCommandsTest, SynthWritesATraceThatLoads) {
  const std::string dir = MakeTempDir();
  const std::string keyframes = WriteFile(dir + "/keyframes.yaml", kKeyframes);
  const auto result = RunAsmv({"trace", "synth", keyframes, "-o", dir + "/trace.yaml"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const sim::Trace trace = sim::LoadTrace(dir + "/trace.yaml");
  ASSERT_EQ(trace.tasks.size(), 2u);
  EXPECT_EQ(trace.tasks[0].part, "block");
  EXPECT_EQ(trace.tasks[0].samples_file, "trace_block.csv");
  EXPECT_EQ(trace.tasks[1].samples.size(), 136u);  // k/90 for k = 0..134 (1.489 s), then 1.5 s
  EXPECT_EQ(trace.tasks[1].release_sample, 135);
}

TEST(TraceCommandsTest, SeedAndRateOptions) {
  const std::string dir = MakeTempDir();
  const std::string keyframes = WriteFile(dir + "/keyframes.yaml", kKeyframes);
  ASSERT_EQ(RunAsmv({"trace", "synth", keyframes, "-o", dir + "/a.yaml"}).exit_code, 0);
  ASSERT_EQ(RunAsmv({"trace", "synth", keyframes, "-o", dir + "/b.yaml", "--seed", "3"}).exit_code, 0);
  ASSERT_EQ(RunAsmv({"trace", "synth", keyframes, "-o", dir + "/c.yaml", "--seed", "4"}).exit_code, 0);
  // Seed 3 is the file's own: the same bytes; seed 4 another tremor.
  EXPECT_EQ(Read(dir + "/a_pin.csv"), Read(dir + "/b_pin.csv"));
  EXPECT_NE(Read(dir + "/a_pin.csv"), Read(dir + "/c_pin.csv"));
  ASSERT_EQ(RunAsmv({"trace", "synth", keyframes, "-o", dir + "/d.yaml", "--rate", "30"}).exit_code, 0);
  EXPECT_EQ(sim::LoadTrace(dir + "/d.yaml").tasks[1].samples.size(), 46u);  // k/30, k = 0..44, then 1.5 s
}

TEST(TraceCommandsTest, BadKeyframesFailWithTheFileAndNoOutput) {
  const std::string dir = MakeTempDir();
  const std::string keyframes =
      WriteFile(dir + "/keyframes.yaml", std::string(kKeyframes) + "    grasp_pose: {}\n");
  const auto result = RunAsmv({"trace", "synth", keyframes, "-o", dir + "/trace.yaml"});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_THAT(result.err, HasSubstr("keyframes.yaml:16:"));
  EXPECT_THAT(result.err, HasSubstr("unknown key 'grasp_pose'"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/trace.yaml"));
  EXPECT_EQ(RunAsmv({"trace", "synth", dir + "/missing.yaml", "-o", dir + "/t.yaml"}).exit_code, 1);
  EXPECT_EQ(RunAsmv({"trace", "synth", keyframes, "-o", dir + "/t.yaml", "--rate", "-5"}).exit_code, 2);
}

// A rate or a keyframe time far too large used to allocate until the process aborted; the
// trace's sample count is checked first. At 1e9 Hz the two tasks (2 s and 1.5 s) would have
// 3.5e9 samples.
TEST(TraceCommandsTest, TraceTooLargeIsRefusedBeforeAllocating) {
  const std::string dir = MakeTempDir();
  const std::string keyframes = WriteFile(dir + "/keyframes.yaml", kKeyframes);
  const auto huge = RunAsmv({"trace", "synth", keyframes, "-o", dir + "/t.yaml", "--rate", "1e9"});
  EXPECT_EQ(huge.exit_code, 1) << huge.err;
  EXPECT_THAT(huge.err, HasSubstr("keyframes.yaml: the trace would have 3.5e+09 samples"));
  EXPECT_THAT(huge.err, HasSubstr("--max-samples"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/t.yaml"));
  // The bound counts duration x rate + 2 per task (a sample to spare for the rounding): at
  // 90 Hz 182 + 137 = 319, within 320, not within 300.
  EXPECT_EQ(RunAsmv({"trace", "synth", keyframes, "-o", dir + "/t.yaml", "--max-samples", "320"}).exit_code, 0);
  EXPECT_EQ(RunAsmv({"trace", "synth", keyframes, "-o", dir + "/u.yaml", "--max-samples", "300"}).exit_code, 1);
}

}  // namespace
}  // namespace asmv
