// asmv teach auto on real exported assemblies: from meshes to a taught, planned scene with
// no hand edits, in the order the sources give.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include "parts/shapes.h"
#include "sim/scene.h"
#include "tests/test_support.h"
#include "tools/base/constants.h"

namespace asmv {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing::RunAsmv;

// Position of `id` in the scene's part order (its insertion order after teach auto).
int Position(const sim::Scene& scene, const std::string& id) { return scene.FindPart(id); }

// A scene taught and planned, and what the commands printed.
struct Taught {
  std::string file;  // scene.yaml
  sim::Scene scene;  // as taught (no meshes)
  std::string teach_out;
  std::string plan_out;
};

// scene init, teach auto (which writes the trace too) and plan in a fresh folder; with
// `decompose_jobs`, `scene check --jobs` first, which decomposes the parts on that many
// threads into the cache the later commands read.
Taught TeachAndPlan(const std::vector<std::string>& init_args, int decompose_jobs = 0) {
  const std::string dir = testing::MakeTempDir();
  Taught taught;
  taught.file = dir + "/scene.yaml";
  std::vector<std::string> args = {"scene", "init"};
  args.insert(args.end(), init_args.begin(), init_args.end());
  args.insert(args.end(), {"--assembled", "-o", taught.file});
  const auto init = RunAsmv(args);
  EXPECT_EQ(init.exit_code, 0) << init.err;
  EXPECT_THAT(init.err, HasSubstr("mates inferred"));
  if (decompose_jobs > 0) {
    const auto check =
        RunAsmv({"scene", "check", taught.file, "--jobs", std::to_string(decompose_jobs)});
    EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
  }
  const auto teach = RunAsmv({"teach", "auto", taught.file});
  EXPECT_EQ(teach.exit_code, 0) << teach.err;
  std::cout << teach.out;  // the order, removals, grasps and the time taken, as figures
  taught.teach_out = teach.out;
  const auto plan = RunAsmv({"plan", taught.file});
  EXPECT_EQ(plan.exit_code, 0) << plan.out << plan.err;
  std::cout << plan.out;
  taught.plan_out = plan.out;
  sim::SceneLoadOptions load;
  load.load_meshes = false;
  taught.scene = sim::LoadScene(taught.file, load);
  return taught;
}

// The counts `asmv validate --all` printed by verdict, or nothing when it printed none.
struct VerdictCounts {
  int valid = 0, unreachable = 0, blocked = 0, unstable = 0, diverged = 0;
  int total() const { return valid + unreachable + blocked + unstable + diverged; }
};
std::optional<VerdictCounts> ParseVerdictCounts(const std::string& validate_out) {
  std::smatch m;
  if (!std::regex_search(validate_out, m,
                         std::regex("all feasible sequences: (\\d+) valid, (\\d+) unreachable, "
                                    "(\\d+) blocked, (\\d+) unstable, (\\d+) diverged"))) {
    return std::nullopt;
  }
  return VerdictCounts{std::stoi(m[1]), std::stoi(m[2]), std::stoi(m[3]), std::stoi(m[4]),
                       std::stoi(m[5])};
}

TEST(TeachAutoTest, AsapBeamIsTaughtBaseFirstThenPostsThenBeams) {
  ASMV_REQUIRE_SHARED_DATA();
  const std::string beam = testing::SharedDataDir() + "/asap/assets/beam_assembly/original";
  const Taught taught = TeachAndPlan({beam, "--units", "cm", "--poses", beam + "/config.json"});
  const sim::Scene& scene = taught.scene;
  ASSERT_EQ(scene.parts.size(), 5u);
  // reference/assembly_ground_truth.json: 6 (base) -> 2, 3 (posts) -> 0, 1 (top beams).
  EXPECT_EQ(Position(scene, "6"), 0);
  for (const char* beam_id : {"0", "1"}) {
    for (const char* post : {"2", "3"}) {
      EXPECT_LT(Position(scene, post), Position(scene, beam_id)) << post << " before " << beam_id;
    }
  }
  // The precedence extracted from that one sequence: the base first, each beam after the post
  // it sits on (2 before 0, 3 before 1). Orders of {2, 3, 0, 1} with two such pairs:
  // 4! / (2 * 2) = 6.
  EXPECT_THAT(taught.plan_out, HasSubstr("feasible sequences: 6\n"));

  // The paper's method on the result: every sequence checked by physics.
  const auto validate = RunAsmv({"validate", taught.file, "--all"});
  ASSERT_EQ(validate.exit_code, 0) << validate.out << validate.err;
  std::cout << validate.out;
  const std::optional<VerdictCounts> counts = ParseVerdictCounts(validate.out);
  ASSERT_TRUE(counts) << validate.out;
  EXPECT_EQ(counts->total(), 6);
  // Every grasp was checked for reach along its whole path: the arm reaches every sample.
  EXPECT_EQ(counts->unreachable, 0);
  // By hand, the product stands in every one of these orders: each post stands on the table
  // through the base's seat (a 12.7 mm square foot, its centre of mass over it), and each beam
  // (76.2 mm long) sits centred on its post's top, its centre of mass over the post's axis,
  // not a cantilever. So every order is valid.
  EXPECT_EQ(counts->valid, 6);
}

// The IndustReal gear set, from its meshes with no hand edits. Teach auto sweeps each part
// with its convex pieces, so `scene check --jobs 2` first decomposes the 20k-50k-triangle
// gears on two threads into the cache the later commands read (CI's cache starts empty; the
// whole test then takes about 230 s alone). CTest gives this test 2 processors and a
// long timeout (tests/tools/CMakeLists.txt).
TEST(TeachAutoTest, IndustRealGearsAreTaughtBaseFirst) {
  ASMV_REQUIRE_SHARED_DATA();
  const Taught taught = TeachAndPlan(
      {testing::SharedDataDir() + "/isaacgymenvs/assets/industreal/mesh/industreal_gears"},
      /*decompose_jobs=*/2);
  const sim::Scene& scene = taught.scene;
  ASSERT_EQ(scene.parts.size(), 4u);
  // reference/assembly_ground_truth.json: base fixed, each gear lowered along -z onto its
  // shaft.
  EXPECT_EQ(Position(scene, "industreal_gear_base"), 0);
  for (const char* gear :
       {"industreal_gear_small", "industreal_gear_medium", "industreal_gear_large"}) {
    EXPECT_GT(Position(scene, gear), 0) << gear;
    EXPECT_THAT(taught.teach_out, HasSubstr(std::string(gear) + ": leaves along [0, 0, 1] (up)"));
    // No planar pair holds a gear (its top and bottom faces, the base under it): each is
    // grasped across a round feature, from above, the fingers open across it and clear of
    // the base's shaft in its bore.
    EXPECT_THAT(taught.teach_out,
                ::testing::ContainsRegex(std::string(gear) + ": across [0-9.]+ m \\(a cylinder of "
                                                             "radius [0-9.]+ m\\), closing along "
                                                             "\\[[-0-9., ]+\\], approaching along "
                                                             "\\[0, 0, -1\\][^\n;]*\n"));
  }
  EXPECT_THAT(taught.teach_out, Not(HasSubstr("they meet")));
  // The precedence from that one sequence: each gear mates onto the base (its bore on a
  // shaft); its path is straight down the shaft, along the teeth of the gears beside it
  // (0.19 mm apart, parallel to the path), so no gear blocks another: 3 gears in any order
  // after the base, 3! = 6.
  EXPECT_THAT(taught.plan_out, HasSubstr("feasible sequences: 6\n"));
  const auto validate = RunAsmv({"validate", taught.file, "--all", "--jobs", "2"});
  ASSERT_EQ(validate.exit_code, 0) << validate.out << validate.err;
  std::cout << validate.out;
  const std::optional<VerdictCounts> counts = ParseVerdictCounts(validate.out);
  ASSERT_TRUE(counts) << validate.out;
  EXPECT_EQ(counts->total(), 6);
  EXPECT_EQ(counts->unreachable, 0);  // every grasp followed by IK along its whole path
  // Each gear rests on its shaft's shoulder, centred on the shaft: stable in every order.
  EXPECT_EQ(counts->unstable, 0);
  EXPECT_EQ(counts->diverged, 0);
  // By hand from the meshes (part frames: the gears' axes at x = 50.75 (small), 20.25
  // (medium) and -30.25 mm (large), each gear's teeth at z 5..15 mm, its hub at z 15..25 mm of
  // radius 8, 15 and 17.5 mm), each gear grasped across its hub from above, the fingertips at
  // z 17.4 mm: above the neighbours' teeth, beside their hubs. Each finger is 15 mm thick and
  // 20 mm wide. Closing along x, the small gear's finger towards the medium gear would span
  // x 27.75..42.75 mm, 7.5 mm into the medium hub (to x = 20.25 + 15 = 35.25 mm): an order
  // placing the medium gear first would block it. Teach auto takes grasps whose fingers are
  // clear of every other part at the assembled pose first: the small gear closes along y, its
  // fingers at x 40.75..60.75 mm, 5.5 mm clear of the medium hub. The large gear's fingers
  // close along x, the one towards the medium gear ending at x = -30.25 + 17.5 + 15 = 2.25 mm,
  // 3 mm short of the medium hub (at 20.25 - 15 = 5.25 mm); the medium gear's close
  // diagonally, clear of the small gear's hub. So no order meets a finger: all 6 are valid.
  EXPECT_THAT(taught.teach_out,
              ::testing::ContainsRegex("industreal_gear_small: across [0-9.]+ m \\([^)]*\\), "
                                       "closing along \\[0, -?1, 0\\]"));
  for (const char* gear :
       {"industreal_gear_small", "industreal_gear_medium", "industreal_gear_large"}) {
    EXPECT_THAT(taught.teach_out,
                ::testing::ContainsRegex(std::string(gear) +
                                         ": [^\n]*, the fingers clear of every other part\\)"));
  }
  EXPECT_EQ(counts->valid, 6);
  EXPECT_EQ(counts->blocked, 0);
  // Rows: rank, verdict, step, part, cause ("-" and no cause for a valid one).
  const std::regex row(R"(\n(\d+) +(\w+) +(\S+) +(\S+) *([^\n]*))");
  int rows = 0;
  for (std::sregex_iterator it(validate.out.begin(), validate.out.end(), row), end; it != end;
       ++it, ++rows) {
    EXPECT_EQ((*it)[2], "valid") << (*it)[1] << " " << (*it)[5];
  }
  EXPECT_EQ(rows, 6) << validate.out;
}

// A box of size `size_mm` (x, y, z) with its lower corner at `corner_mm`, in metres.
parts::TriangleMesh BoxAt(const Eigen::Vector3d& corner_mm, const Eigen::Vector3d& size_mm) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = (corner_mm + size_mm / 2) / kMmPerM;
  return parts::TransformMesh(X, parts::MakeBox(size_mm / kMmPerM));
}

TEST(TeachAutoTest, ABlockUnderARoofLeavesSidewaysThenUp) {
  // A walled tray (walls x -60..-50 and 80..90, y -50..-40 and 40..50, 50 mm high; a floor
  // 10 mm thick between them) with a roof over its -x end (x -49..-3, z 36..40), its pieces
  // 1 mm apart, one part of several shells. A block 20 x 22 x 24 mm (x -30..-10, y -11..11,
  // z 10..34) stands on the floor under the roof: up hits the roof, every other straight move
  // hits a wall, so it leaves by two moves. Along +x the block is free for 90 mm (its face at
  // -10 to the wall at 80); less the 1 mm back-off, a quarter of that (22 mm) leaves it under
  // the roof, half of it (44.5 mm) puts its -x face at 14.5 mm, past the roof's end: then up.
  // Its grasp: from above and from the robot's side (-y) the fingers hit the roof and the
  // front wall, from -x the left wall; from +x, closing across its 22 mm, they are clear.
  const std::string dir = testing::MakeTempDir();
  parts::TriangleMesh tray = BoxAt({-49, -39, 0}, {128, 78, 10});
  AppendMesh(BoxAt({-60, -50, 0}, {10, 100, 50}), tray);
  AppendMesh(BoxAt({80, -50, 0}, {10, 100, 50}), tray);
  AppendMesh(BoxAt({-49, -50, 0}, {128, 10, 50}), tray);
  AppendMesh(BoxAt({-49, 40, 0}, {128, 10, 50}), tray);
  AppendMesh(BoxAt({-49, -39, 36}, {46, 78, 4}), tray);
  parts::WriteBinaryStl(tray, dir + "/tray.stl");
  parts::WriteBinaryStl(BoxAt({-30, -11, 10}, {20, 22, 24}), dir + "/block.stl");
  const auto init = RunAsmv({"scene", "init", dir + "/tray.stl", dir + "/block.stl", "--assembled",
                             "-o", dir + "/scene.yaml"});
  ASSERT_EQ(init.exit_code, 0) << init.err;
  const auto teach = RunAsmv({"teach", "auto", dir + "/scene.yaml"});
  ASSERT_EQ(teach.exit_code, 0) << teach.err;
  for (const char* expected :
       {"taught 2 parts", ": tray block\n",
        "block: leaves along [1, 0, 0] (principal axis) for 0.04",
        " m, then along [0, 0, 1] (up) for ", "block: across 0.022 m, closing along [0, ",
        "approaching along [-1, 0, 0]"}) {
    EXPECT_THAT(teach.out, HasSubstr(expected));
  }
  // teach auto wrote the trace: the one `trace synth` makes from the keyframe file.
  const std::string taught_yaml = testing::ReadFile(dir + "/trace.yaml");
  const std::string taught_csv = testing::ReadFile(dir + "/trace_block.csv");
  const auto synth =
      RunAsmv({"trace", "synth", dir + "/keyframes.yaml", "-o", dir + "/trace.yaml"});
  ASSERT_EQ(synth.exit_code, 0) << synth.err;
  EXPECT_EQ(testing::ReadFile(dir + "/trace.yaml"), taught_yaml);
  EXPECT_EQ(testing::ReadFile(dir + "/trace_block.csv"), taught_csv);
  // The replay follows it: every sample reached, the block released onto the tray.
  const auto plan = RunAsmv({"plan", dir + "/scene.yaml"});
  EXPECT_EQ(plan.exit_code, 0) << plan.out << plan.err;
  EXPECT_THAT(plan.out, HasSubstr("block.on_tray -> tray.mate_block"));
}

// A folder with a scene (`scene init --assembled`) of a ring (outer radius 20 mm, bore 5 mm,
// z 10..20 mm, 64 facets round) on a shaft of radius 4.5 mm standing `shaft_m` from the top
// of a 100 x 100 x 10 mm base; "" (and a test failure) when scene init fails.
std::string RingOnAShaft(double shaft_m) {
  const std::string dir = testing::MakeTempDir();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  parts::TriangleMesh base = BoxAt({-50, -50, 0}, {100, 100, 10});
  X.translation() = Eigen::Vector3d(0, 0, 0.01 + shaft_m / 2);
  AppendMesh(parts::TransformMesh(X, parts::MakeCylinder(0.0045, shaft_m, 32)), base);
  parts::WriteBinaryStl(base, dir + "/base.stl");
  X.translation() = Eigen::Vector3d(0, 0, 0.015);
  parts::WriteBinaryStl(parts::TransformMesh(X, parts::MakeTube(0.005, 0.02, 0.01, 64)),
                        dir + "/ring.stl");
  const auto init = RunAsmv({"scene", "init", dir + "/base.stl", dir + "/ring.stl", "--assembled",
                             "-o", dir + "/scene.yaml"});
  EXPECT_EQ(init.exit_code, 0) << init.err;
  return init.exit_code == 0 ? dir : std::string();
}

TEST(TeachAutoTest, ARingOnAShaftIsGraspedAcrossItsCylinder) {
  // A ring (outer radius 20 mm, bore 5 mm, 10 mm high, z 10..20 mm, 64 facets round) on a
  // shaft of radius 4.5 mm that stands 3 mm into its bore (z 10..13 mm) from a
  // 100 x 100 x 10 mm base: the ring's planar faces are its top and bottom (its facets,
  // 10 x 1.96 mm = 19.6 mm^2, are under the 25 mm^2 a pad needs); closing on them from above
  // is not square to the approach, from the side the lower finger goes into the base. Across
  // its cylinder from above: the closing line along x (the robot's left, [-1, 0, 0]) passes
  // through the 64-gon's vertices at angles 0 and 180 degrees, so the width is the diameter,
  // 2 x 20 = 40 mm, and the fingers open 40 mm across it, 15.5 mm clear of the shaft. The
  // cylinder's radius is the mean
  // distance of its side triangles' centroids, (2 v_k + v_k+1) / 3 and the like:
  // 20 mm x sqrt(5 + 4 cos(2 pi / 64)) / 3 = 19.979 mm.
  const std::string dir = RingOnAShaft(0.003);
  ASSERT_FALSE(dir.empty());
  const auto teach = RunAsmv({"teach", "auto", dir + "/scene.yaml"});
  ASSERT_EQ(teach.exit_code, 0) << teach.err;
  for (const char* expected :
       {": base ring\n", "ring: leaves along [0, 0, 1] (up)",
        "ring: across 0.04 m (a cylinder of radius 0.01998 m), closing along [-1, 0, 0], "
        "approaching along [0, 0, -1]"}) {
    EXPECT_THAT(teach.out, HasSubstr(expected));
  }
  // Plan and validate sweep the fingers open to the grasp's width: clear of the shaft.
  const auto plan = RunAsmv({"plan", dir + "/scene.yaml"});
  EXPECT_EQ(plan.exit_code, 0) << plan.out << plan.err;
  EXPECT_THAT(plan.out, Not(HasSubstr("collides")));
  const auto validate = RunAsmv({"validate", dir + "/scene.yaml", "--all"});
  EXPECT_EQ(validate.exit_code, 0) << validate.out << validate.err;
  EXPECT_THAT(validate.out, HasSubstr("all feasible sequences: 1 valid, 0 unreachable"));
}

TEST(TeachAutoTest, TheFingersOpenAcrossARingClearThePostThroughIt) {
  // The ring of the test above (outer radius 20 mm, bore 5 mm, z 10..20 mm, 64 facets) over a
  // post of radius 4.5 mm through its whole bore and 10 mm above it (z 10..30 mm) on the
  // 100 x 100 x 10 mm base. Grasped across its cylinder from above, the TCP on its axis, the
  // fingertips 15 mm past the TCP and 2 mm above the ring's bottom (z 12 mm; the release up
  // to 3 mm short of that). Open 40 mm across the ring, each finger (15 mm thick, 20 mm wide)
  // spans 20..35 mm from the axis: 15.5 mm clear of the post. Closed, as the replay modelled
  // them without an opening, the two fingers stand side by side on the axis, 30 x 20 mm
  // across, from z 12 mm (15 mm at the most) up: the post (within 4.5 mm of the axis, up to
  // z 30 mm) is inside them, 4.5 mm deep across and 15 mm or more along the axis.
  const std::string dir = RingOnAShaft(0.02);
  ASSERT_FALSE(dir.empty());
  const std::string scene = dir + "/scene.yaml";
  const auto teach = RunAsmv({"teach", "auto", scene});
  ASSERT_EQ(teach.exit_code, 0) << teach.err;
  EXPECT_THAT(teach.out, HasSubstr("ring: across 0.04 m (a cylinder of radius 0.01998 m)"));
  const std::string trace = testing::ReadFile(dir + "/trace.yaml");
  std::smatch opening;
  ASSERT_TRUE(std::regex_search(
      trace, opening, std::regex("part: ring\n(    [^\n]*\n)*    finger_opening: ([0-9.e-]+)")))
      << trace;
  constexpr double kStlRounding_m = 1e-8;  // STL stores single-precision coordinates
  EXPECT_NEAR(std::stod(opening[2]), 0.04, kStlRounding_m);
  const auto open = RunAsmv({"validate", scene, "--all"});
  EXPECT_EQ(open.exit_code, 0) << open.out << open.err;
  EXPECT_THAT(open.out, HasSubstr("all feasible sequences: 1 valid, 0 unreachable, 0 blocked"));
  // An opening wider than the gripper opens (its 0.16 m) is refused with its place: the
  // ring's is line 17 of the trace, its value at column 21.
  testing::WriteFile(
      dir + "/trace.yaml",
      std::regex_replace(trace, std::regex("finger_opening: 0.0399[0-9]*"), "finger_opening: 0.2"));
  const auto wide = RunAsmv({"validate", scene, "--all"});
  EXPECT_EQ(wide.exit_code, 1);
  EXPECT_THAT(wide.err, HasSubstr("trace.yaml:17:21: finger_opening 0.2 m is wider than the "
                                  "gripper opens (gripper_opening 0.16 m)"));
  // The same trace with the fingers closed: the ring's step is blocked by a finger in the post.
  testing::WriteFile(dir + "/trace.yaml",
                     std::regex_replace(trace, std::regex("    finger_opening: [^\n]*\n"), ""));
  const auto closed = RunAsmv({"validate", scene, "--all"});
  EXPECT_EQ(closed.exit_code, 0) << closed.out << closed.err;
  EXPECT_THAT(closed.out, HasSubstr("all feasible sequences: 0 valid, 0 unreachable, 1 blocked"));
  EXPECT_THAT(closed.out,
              ::testing::ContainsRegex("the robot's finger_(left|right), placing ring, runs into "
                                       "base"));
}

TEST(TeachAutoTest, AGraspClearOfAPartPlacedLaterIsPreferred) {
  // A base plate (x -50..50, y -30..30, z 0..10 mm) with a low block A (x -20..0, y -15..15,
  // z 10..30 mm) and a tall block B (x 5..25, y -15..15, z 10..70 mm) on it, 5 mm apart.
  // B is highest, so it leaves first and is inserted last: base, A, B. A's first candidate
  // from above closes on its x faces (30 x 20 = 600 mm^2 against the y faces' 20 x 20 =
  // 400 mm^2): the TCP 8 mm below its top (40% of 20 mm), the fingertips clamped 2 mm above
  // its bottom (z 12 mm), each finger 15 mm thick and 20 mm wide. The one on A's +x face
  // spans x 0..15 mm, z 12..72 mm: 10 mm deep into B (from x = 5 mm), which only the order
  // base, B, A has in place, so that grasp passes when only the parts before A count and
  // validate then blocks that order placing A. Closing on A's y faces instead, the fingers
  // span y 15..30 and -30..-15 mm at x -20..0 mm (the TCP over A's middle, x = -10 mm):
  // 5 mm clear of B, 2 mm above the base. That one is taken, and both orders stand.
  const std::string dir = testing::MakeTempDir();
  parts::WriteBinaryStl(BoxAt({-50, -30, 0}, {100, 60, 10}), dir + "/base.stl");
  parts::WriteBinaryStl(BoxAt({-20, -15, 10}, {20, 30, 20}), dir + "/low.stl");
  parts::WriteBinaryStl(BoxAt({5, -15, 10}, {20, 30, 60}), dir + "/tall.stl");
  const std::string scene = dir + "/scene.yaml";
  const auto init = RunAsmv({"scene", "init", dir + "/base.stl", dir + "/low.stl",
                             dir + "/tall.stl", "--assembled", "-o", scene});
  ASSERT_EQ(init.exit_code, 0) << init.err;
  const auto teach = RunAsmv({"teach", "auto", scene});
  ASSERT_EQ(teach.exit_code, 0) << teach.err;
  EXPECT_THAT(teach.out, HasSubstr(": base low tall\n"));
  EXPECT_THAT(teach.out, ::testing::ContainsRegex("low: across 0.03 m, closing along \\[0, "
                                                  "-?1, 0\\], approaching along \\[0, 0, "
                                                  "-1\\] \\([0-9]+ candidates refused before "
                                                  "it, the fingers clear of every other part\\)"));
  const auto plan = RunAsmv({"plan", scene});
  ASSERT_EQ(plan.exit_code, 0) << plan.out << plan.err;
  EXPECT_THAT(plan.out, HasSubstr("feasible sequences: 2\n"));
  const auto validate = RunAsmv({"validate", scene, "--all"});
  ASSERT_EQ(validate.exit_code, 0) << validate.out << validate.err;
  EXPECT_THAT(validate.out, HasSubstr("all feasible sequences: 2 valid, 0 unreachable, 0 blocked"));
}

TEST(TeachAutoTest, APartWithNoGraspIsNamedWithWhatWasTried) {
  // A disc of radius 100 mm, 10 mm thick, alone on the table: its one pair of planar faces
  // (top and bottom, 10 mm apart) is not square to an approach from above, and from the side
  // the lower finger goes into the table; across its cylinder it is 200 mm, wider than the
  // 160 mm opening less 10 mm, so no grasp point across it.
  const std::string dir = testing::MakeTempDir();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0, 0, 0.005);
  parts::WriteBinaryStl(parts::TransformMesh(X, parts::MakeCylinder(0.1, 0.01, 64)),
                        dir + "/disc.stl");
  const auto init =
      RunAsmv({"scene", "init", dir + "/disc.stl", "--assembled", "-o", dir + "/scene.yaml"});
  ASSERT_EQ(init.exit_code, 0) << init.err;
  const auto teach = RunAsmv({"teach", "auto", dir + "/scene.yaml"});
  EXPECT_EQ(teach.exit_code, 1);
  // Its 64 facets (9.8 x 10 mm) are planar faces too, each pair 199.8 mm apart.
  EXPECT_THAT(teach.err, HasSubstr("part 'disc': no grasp passes: 66 planar faces, 1 pairs"));
  EXPECT_THAT(teach.err, HasSubstr("; 1 round features (outward cylinders), 0 grasp points "
                                   "across them within the opening"));
  EXPECT_THAT(teach.err, HasSubstr("the fingers hit workstation"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/keyframes.yaml"));
}

TEST(TeachAutoTest, ARobotWithoutFingerJointsIsRefused) {
  // An arm of one revolute joint ending in a tcp link, with no prismatic finger joint: teach
  // auto opens the fingers across each grasp, so it names the URDF and what it lacks.
  const std::string dir = testing::MakeTempDir();
  parts::WriteBinaryStl(BoxAt({-10, -10, 0}, {20, 20, 20}), dir + "/block.stl");
  const std::string urdf = testing::WriteFile(dir + "/arm.urdf", R"(<robot name="arm">
  <link name="base"/>
  <link name="arm"><collision><geometry><box size="0.5 0.05 0.05"/></geometry></collision></link>
  <link name="tcp"/>
  <joint name="turn" type="revolute"><parent link="base"/><child link="arm"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="tip" type="fixed"><parent link="arm"/><child link="tcp"/>
    <origin xyz="0.5 0 0"/></joint>
</robot>)");
  const auto init =
      RunAsmv({"scene", "init", dir + "/block.stl", "--assembled", "-o", dir + "/scene.yaml"});
  ASSERT_EQ(init.exit_code, 0) << init.err;
  const auto teach = RunAsmv({"teach", "auto", dir + "/scene.yaml", "--robot", urdf});
  EXPECT_EQ(teach.exit_code, 1);
  EXPECT_THAT(teach.err, HasSubstr("arm.urdf: no prismatic finger joint with a finger link"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/keyframes.yaml"));
}

TEST(TeachAutoTest, ARobotGivenOpensAsFarAsItsFingerJointsAllow) {
  // The shipped gripper with each finger joint limited to 0.05 m instead of 0.08 m: a scene
  // without a robot gets it with an opening of 2 x 0.05 = 0.1 m (not the default 0.16 m,
  // which its fingers cannot make), and a 20 mm cube is taught with it.
  const std::string dir = testing::MakeTempDir();
  parts::WriteBinaryStl(BoxAt({-10, -10, 0}, {20, 20, 20}), dir + "/cube.stl");
  std::string gripper = testing::ReadFile(testing::SourceDir() + "/robots/ur5e/ur5e_gripper.urdf");
  const std::string limit = R"(<limit lower="0" upper="0.08")";
  int limited = 0;
  for (std::size_t at = gripper.find(limit); at != std::string::npos; at = gripper.find(limit)) {
    gripper.replace(at, limit.size(), R"(<limit lower="0" upper="0.05")");
    ++limited;
  }
  ASSERT_EQ(limited, 2);  // finger_left_joint and finger_right_joint
  const std::string urdf = testing::WriteFile(dir + "/narrow_gripper.urdf", gripper);
  const auto init =
      RunAsmv({"scene", "init", dir + "/cube.stl", "--assembled", "-o", dir + "/scene.yaml"});
  ASSERT_EQ(init.exit_code, 0) << init.err;
  const auto teach = RunAsmv({"teach", "auto", dir + "/scene.yaml", "--robot", urdf});
  ASSERT_EQ(teach.exit_code, 0) << teach.err;
  sim::SceneLoadOptions load;
  load.load_meshes = false;
  const sim::Scene scene = sim::LoadScene(dir + "/scene.yaml", load);
  ASSERT_TRUE(scene.robot);
  EXPECT_NEAR(scene.robot->gripper_opening_m, 0.1, 1e-12);
}

TEST(TeachAutoTest, InterlockedPartsAreNamedWithTheDirectionsTried) {
  // A plate held between the two heads of a pin through its hole (an axle with two collars):
  // neither can leave by a straight move. Pin: heads of radius 15 mm, 5 mm thick, shank of
  // radius 5 mm between them (z 5..25 mm); plate 80 x 80 x 20 mm with a hole of radius 6 mm,
  // z 5..25 mm, touching both heads.
  const std::string dir = testing::MakeTempDir();
  const std::vector<Eigen::Vector2d> profile = {{0, 0},         {0.015, 0},     {0.015, 0.005},
                                                {0.005, 0.005}, {0.005, 0.025}, {0.015, 0.025},
                                                {0.015, 0.03},  {0, 0.03}};
  parts::WriteBinaryStl(parts::MakeRevolvedProfile(profile, 32), dir + "/pin.stl");
  parts::Polygon2d outline = {{-0.04, -0.04}, {0.04, -0.04}, {0.04, 0.04}, {-0.04, 0.04}};
  Eigen::Isometry3d up = Eigen::Isometry3d::Identity();
  up.translation().z() = 0.005;
  parts::WriteBinaryStl(
      parts::TransformMesh(
          up, parts::MakeExtrusion(outline, {parts::MakeCirclePolygon(0.006, 32)}, 0.02)),
      dir + "/plate.stl");
  const auto init = RunAsmv({"scene", "init", dir + "/pin.stl", dir + "/plate.stl", "--assembled",
                             "-o", dir + "/scene.yaml"});
  ASSERT_EQ(init.exit_code, 0) << init.err;
  const auto teach = RunAsmv({"teach", "auto", dir + "/scene.yaml"});
  EXPECT_EQ(teach.exit_code, 1);
  EXPECT_THAT(teach.err, HasSubstr("cannot be taken apart"));
  EXPECT_THAT(teach.err, HasSubstr("pin: [0, 0, 1] (up: hits plate)"));
  EXPECT_THAT(teach.err, HasSubstr("plate: [0, 0, 1] (up: hits pin)"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/keyframes.yaml"));
}

}  // namespace
}  // namespace asmv
