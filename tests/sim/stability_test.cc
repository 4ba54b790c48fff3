// Settling under gravity, with verdicts that statics predicts: friction on a slope, a
// beam's centre of mass over its support, a stack, a body in the air, the Factory peg in
// its hole; a diverging simulation; drift measured from reference poses; determinism; bad
// options.

#include "sim/stability.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "parts/shapes.h"
#include "tests/sim/rigid_bodies.h"
#include "tests/test_support.h"
#include "tools/base/constants.h"

namespace asmv::sim {
namespace {

using namespace ::asmv::sim::testing;
using ::testing::HasSubstr;
using ::testing::Not;

const double kDt = DynamicsSettings{}.time_step_s;

Eigen::Isometry3d RotationY(double angle_rad) {
  return Eigen::Isometry3d(Eigen::AngleAxisd(angle_rad, Eigen::Vector3d::UnitY()));
}

// A box on a plane inclined by theta with friction mu is held when tan(theta) < mu.
class SlopeStabilityTest : public ::testing::TestWithParam<double> {};

TEST_P(SlopeStabilityTest, StableExactlyBelowTheFrictionAngle) {
  const double mu = 0.4;
  const double theta = std::atan(mu) + GetParam() * kRadPerDeg;
  StaticBodySpec slope = Table(mu);
  slope.X_WT = RotationY(theta) * Translation(0, 0, -0.05);
  const StabilityResult r =
      Settle({slope},
             {BoxBody("box", {0.05, 0.03, 0.02}, RotationY(theta) * Translation(0, 0, 0.01), mu)});
  ASSERT_EQ(r.bodies.size(), 1u);
  if (std::tan(theta) < mu) {
    EXPECT_EQ(r.verdict, StabilityVerdict::kStable) << r.cause;
    EXPECT_EQ(r.first_moved, -1);
    EXPECT_LT(r.bodies[0].max_drift_m, StabilityOptions{}.max_drift_m);
  } else {
    EXPECT_EQ(r.verdict, StabilityVerdict::kUnstable);
    EXPECT_EQ(r.first_moved, 0);
    EXPECT_TRUE(r.bodies[0].moved);
    EXPECT_THAT(r.cause, HasSubstr("'box' moved first"));
  }
}

// Friction angle atan(0.4) = 21.8 degrees; 4 degrees either side.
INSTANTIATE_TEST_SUITE_P(EitherSideOfTheFrictionAngle, SlopeStabilityTest,
                         ::testing::Values(-4.0, 4.0));

// A 200 x 20 x 10 mm beam lying on a 40 mm wide support post, overhanging to +x: it rests
// when its centre of mass lies over the support's top face, and tips over the edge when
// the centre of mass lies past it (here 10 mm inside or outside the edge at x = 0).
class BeamTest : public ::testing::TestWithParam<double> {};

TEST_P(BeamTest, TipsExactlyWhenTheCentreOfMassIsPastTheSupportEdge) {
  const double com_x = GetParam();
  StaticBodySpec post;
  post.name = "post";
  post.box_size_m = {0.04, 0.04, 0.1};
  post.X_WT = Translation(-0.02, 0, 0.05);  // top face z = 0.1, edge at x = 0
  const StabilityResult r =
      Settle({Table(), post}, {BoxBody("beam", {0.2, 0.02, 0.01}, Translation(com_x, 0, 0.105))});
  if (com_x < 0) {
    EXPECT_EQ(r.verdict, StabilityVerdict::kStable) << r.cause;
  } else {
    EXPECT_EQ(r.verdict, StabilityVerdict::kUnstable);
    EXPECT_GT(r.bodies[0].tilt_deg, 10.0);  // it falls off: far beyond the threshold
  }
}

INSTANTIATE_TEST_SUITE_P(InsideAndPastTheEdge, BeamTest, ::testing::Values(-0.01, 0.01));

TEST(StabilityTest, StackOfThreeBoxesStands) {
  const StabilityResult r = Settle({Table()}, StackOfThree());
  EXPECT_EQ(r.verdict, StabilityVerdict::kStable) << r.cause;
  ASSERT_EQ(r.bodies.size(), 3u);
  for (const BodyDrift& b : r.bodies) {
    EXPECT_FALSE(b.moved) << b.name;
    EXPECT_LT(b.drift_m, 0.1 * StabilityOptions{}.max_drift_m) << b.name;
  }
  EXPECT_TRUE(r.all_asleep);
  EXPECT_LT(r.simulated_time_s, StabilityOptions{}.settle_time_s);  // stopped early
  EXPECT_EQ(r.steps, std::llround(r.simulated_time_s / kDt));
  EXPECT_EQ(r.max_end_speed_m_s, 0.0);  // asleep
}

TEST(StabilityTest, BoxInTheAirFallsAndIsUnstable) {
  const double height = 0.1;  // its bottom 100 mm above the table
  const StabilityResult r = Settle(
      {Table()}, {BoxBody("floating", {0.02, 0.02, 0.02}, Translation(0, 0, height + 0.01))});
  EXPECT_EQ(r.verdict, StabilityVerdict::kUnstable);
  EXPECT_EQ(r.first_moved, 0);
  // It moved when its fall passed the 1 mm threshold: g dt^2 n (n + 1) / 2 > 1 mm after
  // n = 14 steps (semi-implicit Euler; the closed form sqrt(2 d / g) gives 14.3 ms).
  EXPECT_NEAR(r.bodies[0].moved_at_s, 14 * kDt, 1e-12);
  // It lands (after sqrt(2 h / g) = 0.14 s) and ends on the table, 100 mm lower.
  constexpr double kLandingTolerance = 1e-3;  // it may bounce or settle by a little
  EXPECT_NEAR(r.bodies[0].drift_m, height, kLandingTolerance);
}

TEST(StabilityTest, MotionThatHasNotDiedOutIsUnstable) {
  // Settled for 10 ms only, a box released 50 mm above the table has fallen
  // g t^2 / 2 = 0.49 mm (under the 1 mm threshold) but moves at g t = 0.098 m/s.
  StabilityOptions options;
  options.settle_time_s = 0.01;
  const StabilityResult r =
      Settle({Table()}, {BoxBody("falling", {0.02, 0.02, 0.02}, Translation(0, 0, 0.06))}, options);
  EXPECT_EQ(r.verdict, StabilityVerdict::kUnstable);
  EXPECT_EQ(r.first_moved, -1);
  EXPECT_THAT(r.cause, HasSubstr("had not died out"));
  EXPECT_NEAR(r.max_end_speed_m_s, kG * 0.01, 1e-9);  // v = g n dt, exactly up to rounding
  EXPECT_EQ(r.steps, 10);
  // The rest window (0.1 s) is longer than the settle: the mean speed is over all of it,
  // the fall g dt^2 n (n + 1) / 2 over n dt, i.e. g dt (n + 1) / 2 with n = 10.
  EXPECT_NEAR(r.max_window_speed_m_s, kG * kDt * 11 / 2, 1e-9);
  EXPECT_THAT(r.cause, HasSubstr("over the last 0.01 s"));
}

TEST(StabilityTest, RestWindowIsTheLastStepsOfTheSettle) {
  // The same fall with a 4-step window: from step 6 to step 10 it falls
  // g dt^2 (10 * 11 - 6 * 7) / 2 = 34 g dt^2, a mean of 8.5 g dt over 4 dt.
  StabilityOptions options;
  options.settle_time_s = 10 * kDt;
  options.rest_window_s = 4 * kDt;
  const StabilityResult r =
      Settle({Table()}, {BoxBody("falling", {0.02, 0.02, 0.02}, Translation(0, 0, 0.06))}, options);
  EXPECT_EQ(r.verdict, StabilityVerdict::kUnstable);
  EXPECT_NEAR(r.max_window_speed_m_s, 8.5 * kG * kDt, 1e-9);
  EXPECT_EQ(r.max_window_angular_speed_rad_s, 0.0);  // it falls without turning
}

TEST(StabilityTest, FactoryRoundPegRestsInItsHole) {
  ASMV_REQUIRE_SHARED_DATA();
  const auto bodies =
      FactoryRoundPegInHole(asmv::testing::SharedDataDir(), asmv::testing::MakeTempDir());
  const StabilityResult r = Settle({Table()}, bodies);
  EXPECT_EQ(r.verdict, StabilityVerdict::kStable) << r.cause;
  ASSERT_EQ(r.bodies.size(), 2u);
  for (const BodyDrift& b : r.bodies) {
    RecordProperty(b.name + "_drift_um", std::to_string(b.max_drift_m * 1e6));
    EXPECT_FALSE(b.moved) << b.name;
  }
}

// The same beam on a plate of 10 slabs across it (a body of many pieces, whose contact
// points with the beam and with the table are merged into one patch per normal): the beam
// rests on six slabs (the last by 2 mm when inside the edge), and the patch must span them
// out to the plate's edge at x = 0. It rests with its centre of mass 2 mm inside the edge
// and tips 2 mm past it.
class BeamOnManyPiecesTest : public ::testing::TestWithParam<double> {};

TEST_P(BeamOnManyPiecesTest, TipsExactlyWhenTheCentreOfMassIsPastThePlateEdge) {
  const double kPlateX = 0.2, kPlateY = 0.1, kPlateZ = 0.02;
  const DynamicBodySpec plate = SlabPlate("plate", {kPlateX, kPlateY, kPlateZ}, 10,
                                          Translation(-kPlateX / 2, 0, kPlateZ / 2));
  const double com_x = GetParam();
  const StabilityResult r =
      Settle({Table()},
             {plate, BoxBody("beam", {0.2, 0.02, 0.01}, Translation(com_x, 0, kPlateZ + 0.005))});
  ASSERT_EQ(r.bodies.size(), 2u);
  if (com_x < 0) {
    EXPECT_EQ(r.verdict, StabilityVerdict::kStable) << r.cause;
  } else {
    EXPECT_EQ(r.verdict, StabilityVerdict::kUnstable);
    EXPECT_EQ(r.first_moved, 1);
    EXPECT_GT(r.bodies[1].tilt_deg, 10.0);  // it falls off: far beyond the threshold
  }
}

INSTANTIATE_TEST_SUITE_P(InsideAndPastTheEdge, BeamOnManyPiecesTest,
                         ::testing::Values(-0.002, 0.002));

// A plate of many convex pieces with a slot through it (like the die-set's die holder), and
// a thin strip lying across the slot: both are at rest where they are set down, so both fall
// asleep once they have been slow for the sleeping time (0.1 s), a few steps after the start.
// Every piece's top face is an octagon: under the strip, more equally deep corners than a
// patch keeps.
TEST(StabilityTest, StripAcrossASlottedPlateOfManyPiecesFallsAsleep) {
  const double kSlotHalf = 0.015, kPlateHalfX = 0.12, kPlateY = 0.15, kPlateZ = 0.03;
  DynamicBodySpec plate =
      BoxBody("plate", {2 * kPlateHalfX, kPlateY, kPlateZ}, Translation(0, 0, kPlateZ / 2));
  plate.shapes_P.clear();
  const int kPieces = 3;  // per side, along x and along y
  const double piece_x = (kPlateHalfX - kSlotHalf) / kPieces, piece_y = kPlateY / kPieces;
  for (const double side : {-1.0, 1.0}) {
    for (int i = 0; i < kPieces; ++i) {
      for (int j = 0; j < kPieces; ++j) {
        const Eigen::Vector3d centre(side * (kSlotHalf + (i + 0.5) * piece_x),
                                     -kPlateY / 2 + (j + 0.5) * piece_y, 0);
        // An octagonal prism (the box with its vertical edges cut off), so that a contact on
        // its top face has more corners than a patch keeps.
        std::vector<Eigen::Vector3d> corners;
        const double cx = 0.5 * piece_x, cy = 0.5 * piece_y, cut = 0.3 * std::min(cx, cy);
        for (const double z : {-kPlateZ / 2, kPlateZ / 2}) {
          for (const auto& [x, y] : {std::pair{cx, cy - cut},
                                     {cx - cut, cy},
                                     {cut - cx, cy},
                                     {-cx, cy - cut},
                                     {-cx, cut - cy},
                                     {cut - cx, -cy},
                                     {cx - cut, -cy},
                                     {cx, cut - cy}}) {
            corners.push_back(centre + Eigen::Vector3d(x, y, z));
          }
        }
        plate.shapes_P.push_back(parts::ConvexPiece{corners});
      }
    }
  }
  const double kStripZ = 0.003;
  const DynamicBodySpec strip =
      BoxBody("strip", {0.21, 0.04, kStripZ}, Translation(0.045, 0, kPlateZ + kStripZ / 2));
  const StabilityResult r = Settle({Table()}, {plate, strip});
  EXPECT_EQ(r.verdict, StabilityVerdict::kStable) << r.cause;
  EXPECT_TRUE(r.all_asleep);
  // Asleep after the sleeping time and the steps it takes the bodies to sink into the
  // linear slop and stop.
  constexpr double kSettlingAllowance_s = 0.05;
  EXPECT_LT(r.simulated_time_s, 0.1 + kSettlingAllowance_s);
}

TEST(StabilityTest, AbsurdTimeStepDiverges) {
  // The stack of three at a 0.5 s step: in one step gravity alone would move a box by
  // 2.45 m, 60 times its size; the boxes pass through each other and the table and end
  // below the workstation, which no physics can do.
  StabilityOptions options;
  options.dynamics.time_step_s = 0.5;
  const StabilityResult r = Settle({Table()}, StackOfThree(), options);
  EXPECT_EQ(r.verdict, StabilityVerdict::kDiverged) << r.cause;
  ASSERT_TRUE(r.divergence);
  EXPECT_EQ(r.divergence->kind, DivergenceKind::kLeftWorkspace);
  EXPECT_THAT(r.cause, HasSubstr("time step 0.5 s"));
  EXPECT_EQ(r.time_step_s, 0.5);
}

TEST(StabilityTest, HugeInitialOverlapDiverges) {
  // The middle box of the stack sunk 30 mm into the bottom one: pushing them apart lifts
  // it 30 mm, energy that no settle can gain (the allowance is 1 mm for every body).
  std::vector<DynamicBodySpec> bodies = StackOfThree();
  bodies[1].X_WP = Translation(0, 0, 0.03);
  const StabilityResult r = Settle({Table()}, bodies);
  EXPECT_EQ(r.verdict, StabilityVerdict::kDiverged) << r.cause;
  ASSERT_TRUE(r.divergence);
  EXPECT_EQ(r.divergence->kind, DivergenceKind::kEnergyGrowth);
  EXPECT_THAT(r.cause, HasSubstr("energy"));
  // The overlap the two started with is named (the lower id of the pair, equally deep in
  // each other; Bullet's contact points of an overlap this deep are not its exact depth).
  EXPECT_THAT(r.cause, HasSubstr("; the collision shapes of 'box0' started "));
  EXPECT_THAT(r.cause, HasSubstr(" mm deep in those of 'box1', which the settle pushes apart"));
}

// A 10 mm steel cube sunk 1.5 mm into the top of a 200 x 200 x 40 mm slab on the table: the
// solver pushes the overlap apart, lifting the cube 1.5 mm, past the 1 mm drift threshold, and
// the cause says where that came from, with the overlap's depth (the clipped faces' exact
// 1.5 mm). The energy gained, 7.85 g x g x 1.5 mm, is far below the allowance of lifting both
// bodies 1 mm (12.57 kg x g x 1 mm), so the settle does not diverge. Resting on the slab
// instead, the cube is stable and the cause empty; a cube in the air falls with no overlap
// to name.
TEST(StabilityTest, AnOverlapAtTheStartIsNamedInTheCause) {
  const auto settle = [](double cube_bottom_z) {
    return Settle({Table()},
                  {BoxBody("slab", {0.2, 0.2, 0.04}, Translation(0, 0, 0.02)),
                   BoxBody("cube", {0.01, 0.01, 0.01}, Translation(0, 0, cube_bottom_z + 0.005))});
  };
  const StabilityResult sunk = settle(0.04 - 0.0015);
  ASSERT_EQ(sunk.verdict, StabilityVerdict::kUnstable) << sunk.cause;
  ASSERT_GE(sunk.first_moved, 0);
  EXPECT_EQ(sunk.bodies[sunk.first_moved].name, "cube");
  EXPECT_THAT(sunk.cause, HasSubstr("'cube' moved first"));
  EXPECT_THAT(sunk.cause,
              HasSubstr("; its collision shapes started 1.500 mm deep in those of 'slab', which "
                        "the settle pushes apart"));
  const StabilityResult resting = settle(0.04);
  EXPECT_EQ(resting.verdict, StabilityVerdict::kStable) << resting.cause;
  EXPECT_EQ(resting.cause, "");
  const StabilityResult falling = settle(0.06);
  EXPECT_EQ(falling.verdict, StabilityVerdict::kUnstable);
  EXPECT_THAT(falling.cause, Not(HasSubstr("collision shapes")));
}

// Two boxes resting on the table, one 3 mm beside its reference pose (pushed there before
// the settle), the other at it: against the references the first has moved from the first
// step (3 mm > 1 mm) and the settle is unstable although nothing moves; the other stays. The
// watcher sees every step.
TEST(StabilityTest, DriftIsMeasuredFromTheReferencePoses) {
  DynamicsWorld world;
  world.AddStaticBody(Table());
  const RigidBodyId pushed =
      world.AddDynamicBody(BoxBody("pushed", {0.04, 0.04, 0.04}, Translation(0.003, 0, 0.02)));
  const RigidBodyId stayed =
      world.AddDynamicBody(BoxBody("stayed", {0.04, 0.04, 0.04}, Translation(0.2, 0, 0.02)));
  SettleWatch watch;
  watch.X_WP_reference.resize(world.BodyCount());
  watch.X_WP_reference[pushed] = Translation(0, 0, 0.02);
  watch.X_WP_reference[stayed] = Translation(0.2, 0, 0.02);
  watch.reference_name = "assembled pose";
  std::int64_t watched = 0;
  watch.after_step = [&](const DynamicsWorld& w) {
    ++watched;
    EXPECT_EQ(w.step_count(), watched);
  };
  const StabilityResult r = SettleWorld(world, StabilityOptions{}, watch);
  EXPECT_EQ(r.verdict, StabilityVerdict::kUnstable);
  EXPECT_EQ(watched, r.steps);
  ASSERT_EQ(r.bodies.size(), 2u);
  constexpr double kRestTolerance = 1e-5;  // m: resting boxes sink by the 1 um slop
  EXPECT_NEAR(r.bodies[0].drift_m, 0.003, kRestTolerance);
  EXPECT_TRUE(r.bodies[0].moved);
  EXPECT_EQ(r.bodies[0].moved_at_s, kDt);
  EXPECT_LT(r.bodies[1].drift_m, kRestTolerance);
  EXPECT_FALSE(r.bodies[1].moved);
  EXPECT_EQ(r.first_moved, 0);
  EXPECT_THAT(r.cause, HasSubstr("'pushed' moved first"));
  EXPECT_THAT(r.cause, HasSubstr("3.00"));
  EXPECT_THAT(r.cause, HasSubstr("from its assembled pose"));
  // Measured from where they start, the same world is stable.
  DynamicsWorld again;
  again.AddStaticBody(Table());
  again.AddDynamicBody(BoxBody("pushed", {0.04, 0.04, 0.04}, Translation(0.003, 0, 0.02)));
  again.AddDynamicBody(BoxBody("stayed", {0.04, 0.04, 0.04}, Translation(0.2, 0, 0.02)));
  EXPECT_EQ(SettleWorld(again).verdict, StabilityVerdict::kStable);
}

TEST(StabilityTest, SettleIsDeterministic) {
  std::vector<DynamicBodySpec> bodies = StackOfThree();
  bodies[2].X_WP = Translation(0.025, 0, 0.1);  // centre of mass past the edge: it tips off
  const StabilityResult a = Settle({Table()}, bodies);
  const StabilityResult b = Settle({Table()}, bodies);
  EXPECT_EQ(a.verdict, StabilityVerdict::kUnstable);
  ASSERT_EQ(a.bodies.size(), b.bodies.size());
  for (size_t k = 0; k < a.bodies.size(); ++k) {
    EXPECT_EQ(a.bodies[k].drift_m, b.bodies[k].drift_m);
    EXPECT_EQ(a.bodies[k].tilt_deg, b.bodies[k].tilt_deg);
    EXPECT_EQ(a.bodies[k].moved_at_s, b.bodies[k].moved_at_s);
  }
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.cause, b.cause);
}

TEST(StabilityTest, BadOptionsAreRejected) {
  StabilityOptions options;
  options.settle_time_s = 0;
  asmv::testing::ExpectError([&] { Settle({Table()}, StackOfThree(), options); },
                             {"settle_time_s must be positive"});
  options = {};
  options.max_tilt_deg = -1;
  asmv::testing::ExpectError([&] { Settle({Table()}, StackOfThree(), options); },
                             {"max_tilt_deg must be positive"});
}

}  // namespace
}  // namespace asmv::sim
