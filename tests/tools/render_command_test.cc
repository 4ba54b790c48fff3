// asmv render, end to end through the command line on the shipped bridge (4 parts).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/render/filmstrip.h"
#include "sim/render/png_file.h"
#include "tests/test_support.h"

namespace asmv {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::MakeTempDir;
using testing::ReadFile;
using testing::RunAsmv;

std::string Bridge() { return testing::SourceDir() + "/scenes/bridge"; }

std::vector<std::string> Files(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(RenderCommandTest, FilmstripOfEveryStepAndTheAssembly) {
  const std::string out = MakeTempDir() + "/pictures";
  const auto result = RunAsmv({"render", Bridge(), "--size", "160x120", "-o", out});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(Files(out), (std::vector<std::string>{"assembly.png", "step_00.png", "step_01.png",
                                                  "step_02.png", "step_03.png"}));
  for (const std::string& name : Files(out)) {
    const render::Image image = render::ReadPng(out + "/" + name);
    EXPECT_EQ(image.width, 160) << name;
    EXPECT_EQ(image.height, 120) << name;
  }
  EXPECT_THAT(result.out, HasSubstr("step 2 (beam): " + out + "/step_02.png"));
  // Each step adds a part: no two pictures are the same.
  for (const std::string& a : Files(out)) {
    for (const std::string& b : Files(out)) {
      if (a < b) {
        EXPECT_NE(ReadFile(out + "/" + a), ReadFile(out + "/" + b)) << a << " " << b;
      }
    }
  }
}

TEST(RenderCommandTest, OneStepOfAGivenSequenceWithTheRobot) {
  const std::string dir = MakeTempDir();
  const std::vector<std::string> args = {
      "render", Bridge(), "--sequence", "post_b post_a tower beam",
      "--step", "0",      "--q",        "0,-1.2,1.4,-1.8,-1.57,0",
      "--size", "200x100"};
  std::vector<std::string> first = args;
  first.insert(first.end(), {"-o", dir + "/a"});
  const auto result = RunAsmv(first);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(Files(dir + "/a"), std::vector<std::string>{"step_00.png"});
  EXPECT_THAT(result.out, HasSubstr("step 0 (post_b)"));
  const render::Image image = render::ReadPng(dir + "/a/step_00.png");
  EXPECT_EQ(image.width, 200);
  EXPECT_EQ(image.height, 100);
  // The same command gives the same bytes; the taught order's first step (post_a) differs.
  std::vector<std::string> again = args;
  again.insert(again.end(), {"-o", dir + "/b"});
  ASSERT_EQ(RunAsmv(again).exit_code, 0);
  EXPECT_EQ(ReadFile(dir + "/a/step_00.png"), ReadFile(dir + "/b/step_00.png"));
  ASSERT_EQ(RunAsmv({"render", Bridge(), "--step", "0", "--q", "0,-1.2,1.4,-1.8,-1.57,0", "--size",
                     "200x100", "-o", dir + "/c"})
                .exit_code,
            0);
  EXPECT_NE(ReadFile(dir + "/a/step_00.png"), ReadFile(dir + "/c/step_00.png"));
}

TEST(RenderCommandTest, CameraOptions) {
  const std::string dir = MakeTempDir();
  ASSERT_EQ(RunAsmv({"render", Bridge(), "--step", "3", "--size", "80x60", "--camera",
                     "0,1.5,0.6,0,0.5,0.05", "--fov", "30", "-o", dir + "/eye"})
                .exit_code,
            0);
  ASSERT_EQ(RunAsmv({"render", Bridge(), "--step", "3", "--size", "80x60", "--camera", "0,-1,-1",
                     "--no-edges", "-o", dir + "/direction"})
                .exit_code,
            0);
  EXPECT_TRUE(fs::exists(dir + "/eye/step_03.png"));
  EXPECT_TRUE(fs::exists(dir + "/direction/step_03.png"));
}

// scenes/bridge/README.md, rank 4: the beam on post_a alone tips at step 1. The strip ends
// there; its frame holds the step as placed and after settling side by side.
TEST(RenderCommandTest, ValidateMarksWhyTheSequenceFails) {
  const std::string out = MakeTempDir() + "/unstable";
  const auto result = RunAsmv({"render", Bridge(), "--sequence", "post_a beam post_b tower",
                               "--validate", "--size", "160x120", "-o", out});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(Files(out),
            (std::vector<std::string>{"filmstrip.json", "step_00.png", "step_01.png"}));
  EXPECT_THAT(result.out, HasSubstr("verdict: unstable at step 1 (beam)"));
  EXPECT_EQ(render::ReadPng(out + "/step_00.png").width, 160);
  const render::Image failing = render::ReadPng(out + "/step_01.png");
  EXPECT_EQ(failing.width, 320);
  EXPECT_EQ(failing.height, 120);
  const auto json = nlohmann::json::parse(ReadFile(out + "/filmstrip.json"));
  EXPECT_EQ(json["verdict"], "unstable");
  EXPECT_EQ(json["step"], 1);
  EXPECT_EQ(json["part"], "beam");
  EXPECT_EQ(json["sequence"], nlohmann::json({"post_a", "beam", "post_b", "tower"}));
  EXPECT_TRUE(json["assembly"].is_null());
  ASSERT_EQ(json["frames"].size(), 2u);
  EXPECT_EQ(json["frames"][0]["verdict"], "valid");
  EXPECT_TRUE(json["frames"][0]["marks"].empty());
  const auto& frame = json["frames"][1];
  EXPECT_EQ(frame["file"], "step_01.png");
  EXPECT_EQ(frame["views"], nlohmann::json({"as placed", "after settling"}));
  ASSERT_EQ(frame["marks"].size(), 2u);
  EXPECT_EQ(frame["marks"][0]["kind"], "failing");
  EXPECT_EQ(frame["marks"][0]["colour"], "#dc0000");  // kFailingColour (220, 0, 0)
  EXPECT_EQ(frame["marks"][1]["kind"], "moved");
  EXPECT_EQ(frame["marks"][1]["name"], "beam");
  EXPECT_GT(frame["marks"][1]["tilt_deg"].get<double>(), 10);  // README: about 28 degrees
  EXPECT_THAT(frame["caption"].get<std::string>(), HasSubstr("step 1 (beam): unstable"));
  // Some pixel of the failing frame is the failing colour at full light (a face square to
  // the headlight) or a shade of it: red with neither green nor blue.
  bool red = false;
  for (int y = 0; y < failing.height && !red; ++y) {
    for (int x = 0; x < failing.width / 2 && !red; ++x) {
      const render::Rgb p = failing.At(x, y);
      red = p.r > 60 && p.g == 0 && p.b == 0;
    }
  }
  EXPECT_TRUE(red);
}

TEST(RenderCommandTest, ValidateOnAValidSequenceMarksNothing) {
  const std::string out = MakeTempDir() + "/valid";
  const auto result = RunAsmv({"render", Bridge(), "--sequence", "post_a post_b beam tower",
                               "--validate", "--size", "160x120", "-o", out});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(Files(out), (std::vector<std::string>{"assembly.png", "filmstrip.json", "step_00.png",
                                                  "step_01.png", "step_02.png", "step_03.png"}));
  EXPECT_THAT(result.out, HasSubstr("verdict: valid"));
  const auto json = nlohmann::json::parse(ReadFile(out + "/filmstrip.json"));
  EXPECT_EQ(json["verdict"], "valid");
  EXPECT_TRUE(json["step"].is_null());
  EXPECT_EQ(json["assembly"], "assembly.png");
  ASSERT_EQ(json["frames"].size(), 4u);
  for (const auto& frame : json["frames"]) EXPECT_TRUE(frame["marks"].empty());
}

TEST(RenderCommandTest, ValidateStepPastTheFailureIsAnError) {
  const std::string out = MakeTempDir() + "/none";
  const auto result = RunAsmv({"render", Bridge(), "--sequence", "post_a beam post_b tower",
                               "--validate", "--step", "2", "--size", "80x60", "-o", out});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_THAT(result.err, HasSubstr("--step 2: the sequence fails at step 1 (beam, unstable)"));
  EXPECT_FALSE(fs::exists(out));
}

TEST(RenderCommandTest, BadInputIsAnErrorAndWritesNothing) {
  const std::string out = MakeTempDir() + "/none";
  const auto expect_error = [&](std::vector<std::string> args,
                                const std::vector<std::string>& parts) {
    args.insert(args.begin(), {"render", Bridge()});
    args.insert(args.end(), {"-o", out});
    const auto result = RunAsmv(args);
    EXPECT_EQ(result.exit_code, 1) << result.err;
    for (const std::string& part : parts) EXPECT_THAT(result.err, HasSubstr(part));
    EXPECT_FALSE(fs::exists(out)) << args[2];
  };
  expect_error({"--size", "0x120"}, {"image size 0x120"});
  expect_error({"--size", "640"}, {"--size '640'", "WIDTHxHEIGHT"});
  expect_error({"--size", "100000x10"}, {"image size 100000x10"});
  expect_error({"--sequence", "post_a post_b towr beam"}, {"unknown part 'towr'", "tower"});
  expect_error({"--sequence", "post_a post_b beam"}, {"'tower' is missing"});
  expect_error({"--step", "4"}, {"--step 4", "4 steps, 0 to 3"});
  expect_error({"--step", "-1"}, {"--step -1"});
  expect_error({"--q", "0,0"}, {"ur5e_gripper.urdf", "6 joints, got 2"});
  expect_error({"--q", "0,x"}, {"--q", "'x' is not a number"});
  expect_error({"--camera", "1,2"}, {"--camera '1,2'", "got 2 numbers"});
  expect_error({"--camera", "0,0,0"}, {"view direction"});
  expect_error({"--fov", "0"}, {"field of view 0"});
}

}  // namespace
}  // namespace asmv
