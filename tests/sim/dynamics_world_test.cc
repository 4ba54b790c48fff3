// The dynamics world against closed-form mechanics: free fall, sliding on a slope, a
// kinematic pusher, a grasp; setting poses, contacts on and off, the touching pairs; pose
// conversions; determinism; bad input.

#include "sim/bullet/dynamics_world.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <thread>
#include <vector>

#include "parts/shapes.h"
#include "tests/sim/rigid_bodies.h"
#include "tests/test_support.h"
#include "tools/base/constants.h"

namespace asmv::sim {
namespace {

using namespace ::asmv::sim::testing;

const double kDt = DynamicsSettings{}.time_step_s;

// Steps `world` for `seconds` (a whole number of steps).
void StepFor(DynamicsWorld& world, double seconds) {
  const long steps = std::lround(seconds / world.settings().time_step_s);
  for (long k = 0; k < steps; ++k) world.Step();
}

Eigen::Isometry3d RotationY(double angle_rad) {
  return Eigen::Isometry3d(Eigen::AngleAxisd(angle_rad, Eigen::Vector3d::UnitY()));
}

TEST(DynamicsWorldTest, FreeFallDropsHalfGTSquared) {
  DynamicsWorld world;
  world.AddStaticBody(Table());
  const RigidBodyId box =
      world.AddDynamicBody(BoxBody("box", {0.02, 0.02, 0.02}, Translation(0.1, 0.2, 0.5)));
  const double t = 0.2;  // falls 0.196 m: still 0.29 m above the table
  StepFor(world, t);
  const RigidBodyState s = world.State(box);
  // Bullet integrates semi-implicitly (v += g dt, then x += v dt), so after n steps the
  // drop is g dt^2 n (n + 1) / 2 = g t^2 / 2 + g t dt / 2: that second term, plus
  // rounding, is the tolerance against the closed form.
  const double kIntegratorTolerance = 0.5 * kG * t * kDt + 1e-9;
  EXPECT_NEAR(0.5 - s.X_WP.translation().z(), 0.5 * kG * t * t, kIntegratorTolerance);
  EXPECT_NEAR(-s.v_WCm.z(), kG * t, 1e-9);  // v = g n dt exactly, up to rounding
  EXPECT_NEAR(s.X_WP.translation().x(), 0.1, 1e-12);
  EXPECT_NEAR(s.X_WP.translation().y(), 0.2, 1e-12);
  EXPECT_TRUE(s.X_WP.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  EXPECT_FALSE(s.sleeping);
}

// A box on a plane inclined by theta with Coulomb friction mu stays when tan(theta) < mu;
// otherwise it slides with acceleration g (sin theta - mu cos theta) down the slope.
class SlopeTest : public ::testing::TestWithParam<double> {};

TEST_P(SlopeTest, BoxSlidesExactlyWhenTanAngleExceedsFriction) {
  const double mu = 0.5;
  const double theta = std::atan(mu) + GetParam() * kRadPerDeg;
  DynamicsWorld world;
  StaticBodySpec slope = Table(mu);
  slope.X_WT = RotationY(theta) * Translation(0, 0, -0.05);  // top face through the origin
  world.AddStaticBody(slope);
  // A 40 mm cube resting on the slope's top face at the origin.
  const RigidBodyId box = world.AddDynamicBody(
      BoxBody("box", {0.04, 0.04, 0.04}, RotationY(theta) * Translation(0, 0, 0.02), mu));
  const double t = 0.5;
  StepFor(world, t);
  const Eigen::Vector3d down_slope_W = RotationY(theta) * Eigen::Vector3d(1, 0, 0);
  const Eigen::Vector3d start = RotationY(theta) * Eigen::Vector3d(0, 0, 0.02);
  const double travel = (world.State(box).p_WCm - start).dot(down_slope_W);
  const double a = kG * (std::sin(theta) - mu * std::cos(theta));
  if (a <= 0) {
    // Held by static friction: it may settle into its contact by micrometres only.
    constexpr double kRestingTolerance = 1e-5;
    EXPECT_NEAR(travel, 0.0, kRestingTolerance);
  } else {
    // Slides: 1/2 a t^2 (6 cm for +5 degrees). The solver's friction and the first steps
    // of contact change it by a few per cent.
    const double kSlideTolerance = 0.05 * 0.5 * a * t * t;
    EXPECT_NEAR(travel, 0.5 * a * t * t, kSlideTolerance);
  }
}

// Friction angle atan(0.5) = 26.57 degrees; 5 degrees either side.
INSTANTIATE_TEST_SUITE_P(EitherSideOfTheFrictionAngle, SlopeTest, ::testing::Values(-5.0, 5.0));

TEST(DynamicsWorldTest, PartFrameAwayFromCentreOfMassRoundTrips) {
  // A box whose mesh lies off the part origin and turned, so the body frame (centre of
  // mass, principal axes) differs from P. Resting on the table, its X_WP must come back
  // as placed, and it must stay put.
  const Eigen::Isometry3d X_PS =
      Translation(0.1, -0.05, 0.03) *
      Eigen::Isometry3d(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  const parts::TriangleMesh mesh_P = parts::TransformMesh(X_PS, parts::MakeBox({0.06, 0.03, 0.02}));
  DynamicBodySpec body;
  body.name = "offset box";
  body.shapes_P = {parts::ConvexPiece{mesh_P.vertices}};
  body.mass = parts::ComputeMassProperties(mesh_P, kSteelDensity);
  // Mesh bottom at z = 0.03 - 0.01 in P: the part origin 20 mm below the table top.
  body.X_WP = Translation(0.2, 0.1, -0.02) *
              Eigen::Isometry3d(Eigen::AngleAxisd(-1.0, Eigen::Vector3d::UnitZ()));
  DynamicsWorld world;
  world.AddStaticBody(Table());
  const RigidBodyId id = world.AddDynamicBody(body);
  EXPECT_TRUE(world.State(id).X_WP.isApprox(body.X_WP, 1e-12));
  EXPECT_TRUE(world.State(id).p_WCm.isApprox(body.X_WP * body.mass.p_PCm, 1e-12));
  StepFor(world, 0.5);
  constexpr double kRestingTolerance = 1e-5;  // settling into the contact, metres
  EXPECT_LT((world.State(id).X_WP.translation() - body.X_WP.translation()).norm(),
            kRestingTolerance);
  EXPECT_TRUE(world.State(id).X_WP.linear().isApprox(body.X_WP.linear(), 1e-4));
}

TEST(DynamicsWorldTest, KinematicBodyPushesABoxAndIsNotPushed) {
  DynamicsWorld world;
  world.AddStaticBody(Table());
  const RigidBodyId box =
      world.AddDynamicBody(BoxBody("box", {0.04, 0.04, 0.04}, Translation(0, 0, 0.02)));
  // A 10 x 100 x 30 mm paddle 1 mm above the table, its front face 20 mm behind the box's
  // back face, moving +x at 0.1 m/s for 1 s: it meets the box after 0.2 s and pushes it
  // 80 mm. Friction keeps the box against it: at the end the box's back face touches the
  // paddle's front face.
  const double paddle_start_x = -0.02 - 0.02 - 0.005;
  parts::BoxShape paddle_shape;
  paddle_shape.half_extents_m = {0.005, 0.05, 0.015};
  const RigidBodyId paddle =
      world.AddKinematicBody("paddle", {paddle_shape}, Translation(paddle_start_x, 0, 0.016));
  const double speed = 0.1;
  const int steps = 1000;
  for (int k = 1; k <= steps; ++k) {
    world.SetKinematicPose(paddle, Translation(paddle_start_x + speed * k * kDt, 0, 0.016));
    world.Step();
  }
  const double paddle_x = paddle_start_x + speed * steps * kDt;
  EXPECT_NEAR(world.State(paddle).X_WP.translation().x(), paddle_x, 1e-12);  // not pushed
  const RigidBodyState s = world.State(box);
  // The box is pushed along the paddle's velocity; contact takes up to a step's travel
  // (0.1 mm) plus the margins to close.
  constexpr double kContactTolerance = 0.3e-3;
  EXPECT_NEAR(s.p_WCm.x() - 0.02, paddle_x + 0.005, kContactTolerance);
  EXPECT_NEAR(s.p_WCm.y(), 0.0, kContactTolerance);
  EXPECT_NEAR(s.p_WCm.z(), 0.02, kContactTolerance);
  EXPECT_NEAR(s.v_WCm.x(), speed, 0.01);
}

TEST(DynamicsWorldTest, GraspCarriesABoxAndReleaseLetsItFall) {
  DynamicsWorld world;
  world.AddStaticBody(Table());
  const RigidBodyId box =
      world.AddDynamicBody(BoxBody("box", {0.03, 0.03, 0.03}, Translation(0, 0, 0.015)));
  // A gripper block just above the box (not touching it).
  parts::BoxShape hand_shape;
  hand_shape.half_extents_m = {0.01, 0.01, 0.01};
  const Eigen::Isometry3d hand_start = Translation(0, 0, 0.045);
  const RigidBodyId hand = world.AddKinematicBody("hand", {hand_shape}, hand_start);
  StepFor(world, 0.05);
  const GraspId grasp = world.Grasp(box, hand);
  // Lift by 0.2 m in 0.5 s and along x by 0.1 m, then hold still for 0.2 s.
  const int lift_steps = 500;
  for (int k = 1; k <= lift_steps + 200; ++k) {
    const double s = std::min(1.0, static_cast<double>(k) / lift_steps);
    world.SetKinematicPose(hand, Translation(0.1 * s, 0, 0.045 + 0.2 * s));
    world.Step();
  }
  // The box hangs 30 mm below the hand's centre: the constraint holds it to a fraction
  // of a millimetre against gravity.
  constexpr double kHoldTolerance = 1e-4;
  const RigidBodyState held = world.State(box);
  EXPECT_NEAR(held.p_WCm.x(), 0.1, kHoldTolerance);
  EXPECT_NEAR(held.p_WCm.z(), 0.215, kHoldTolerance);
  EXPECT_LT(held.v_WCm.norm(), 1e-3);
  world.Release(grasp);
  const double t = 0.1;  // falls 49 mm, still 150 mm above the table
  StepFor(world, t);
  const double kIntegratorTolerance = 0.5 * kG * t * kDt + kHoldTolerance;  // as in free fall
  EXPECT_NEAR(held.p_WCm.z() - world.State(box).p_WCm.z(), 0.5 * kG * t * t, kIntegratorTolerance);
  EXPECT_NEAR(world.State(box).p_WCm.x(), held.p_WCm.x(), kHoldTolerance);
}

// A box set back up where it fell from starts again at rest: it falls g t^2 / 2 again.
TEST(DynamicsWorldTest, SetPosePutsADynamicBodyThereAtRest) {
  DynamicsWorld world;
  const Eigen::Isometry3d top = Translation(0, 0, 1.0);
  const RigidBodyId box = world.AddDynamicBody(BoxBody("box", {0.02, 0.02, 0.02}, top));
  const double t = 0.1;
  StepFor(world, t);
  const double fallen = top.translation().z() - world.State(box).p_WCm.z();
  EXPECT_GT(world.State(box).v_WCm.norm(), 0.5 * kG * t);  // falling at about g t
  world.SetPose(box, top);
  const RigidBodyState reset = world.State(box);
  EXPECT_TRUE(reset.X_WP.isApprox(top, 1e-12));
  EXPECT_EQ(reset.v_WCm.norm(), 0.0);
  EXPECT_EQ(reset.w_WP.norm(), 0.0);
  StepFor(world, t);
  // The same fall from rest, to the bit: the same steps from the same state.
  EXPECT_EQ(top.translation().z() - world.State(box).p_WCm.z(), fallen);
}

// A kinematic body jumped with SetPose stands still over the next step; moved with
// SetKinematicPose it has the speed that covers the distance in one step.
TEST(DynamicsWorldTest, SetPoseOfAKinematicBodyGivesItNoSpeed) {
  DynamicsWorld world;
  parts::BoxShape shape;
  shape.half_extents_m = {0.01, 0.01, 0.01};
  const RigidBodyId hand = world.AddKinematicBody("hand", {shape}, Translation(0, 0, 0.5));
  world.SetPose(hand, Translation(0.3, 0, 0.5));
  world.Step();
  EXPECT_TRUE(world.State(hand).X_WP.isApprox(Translation(0.3, 0, 0.5), 1e-12));
  EXPECT_LT(world.State(hand).v_WCm.norm(), 1e-9);
  world.SetKinematicPose(hand, Translation(0.301, 0, 0.5));
  world.Step();
  constexpr double kSpeedTolerance = 1e-6;  // m/s: rounding of a 1 mm move in mm units
  EXPECT_NEAR(world.State(hand).v_WCm.x(), 0.001 / kDt, kSpeedTolerance);
}

// A box resting on the table touches it over its bottom face, sunk by about the solver's
// 1 um slop; a box in the air touches nothing.
TEST(DynamicsWorldTest, ContactsListTheTouchingPairsWithTheirDepth) {
  DynamicsWorld world;
  EXPECT_TRUE(world.Contacts().empty());
  const RigidBodyId table = world.AddStaticBody(Table());
  const RigidBodyId box =
      world.AddDynamicBody(BoxBody("box", {0.04, 0.04, 0.04}, Translation(0.1, 0, 0.02)));
  world.AddDynamicBody(BoxBody("floating", {0.04, 0.04, 0.04}, Translation(-0.2, 0, 0.5)));
  StepFor(world, 0.05);
  const std::vector<BodyContact> contacts = world.Contacts();
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_EQ(contacts[0].a, table);
  EXPECT_EQ(contacts[0].b, box);
  ASSERT_GE(contacts[0].points.size(), 3u);  // a face, not a corner
  constexpr double kSlopTolerance = 1e-5;    // m: the slop (1 um) and a step of sinking
  for (const ContactPoint& p : contacts[0].points) {
    EXPECT_GE(p.depth_m, 0.0);
    EXPECT_LT(p.depth_m, kSlopTolerance);
    EXPECT_NEAR(p.point_W.z(), 0.0, kSlopTolerance);
    EXPECT_LE(std::abs(p.point_W.x() - 0.1), 0.02 + kSlopTolerance);  // under the box
    EXPECT_LE(std::abs(p.point_W.y()), 0.02 + kSlopTolerance);
  }
  for (size_t k = 1; k < contacts[0].points.size(); ++k) {
    EXPECT_GE(contacts[0].points[k - 1].depth_m, contacts[0].points[k].depth_m);
  }
}

// With the pair's contacts off, a paddle passes through the box it would push, and a box
// falls through the one below it; turned back on, the paddle pushes again.
TEST(DynamicsWorldTest, PairCollisionOffLetsBodiesPassThroughEachOther) {
  DynamicsWorld world;
  const RigidBodyId table = world.AddStaticBody(Table());
  const RigidBodyId box =
      world.AddDynamicBody(BoxBody("box", {0.04, 0.04, 0.04}, Translation(0, 0, 0.02)));
  const RigidBodyId above =
      world.AddDynamicBody(BoxBody("above", {0.02, 0.02, 0.02}, Translation(0, 0, 0.06)));
  parts::BoxShape paddle_shape;
  paddle_shape.half_extents_m = {0.005, 0.05, 0.01};
  const RigidBodyId paddle =
      world.AddKinematicBody("paddle", {paddle_shape}, Translation(-0.1, 0, 0.011));
  world.SetPairCollision(box, paddle, false);
  world.SetPairCollision(box, above, false);
  world.SetPairCollision(table, paddle, false);  // never collide: accepted as it is
  for (int k = 1; k <= 200; ++k) {               // 0.2 m in 0.2 s: through the box and out
    world.SetKinematicPose(paddle, Translation(-0.1 + 0.001 * k, 0, 0.011));
    world.Step();
  }
  constexpr double kRestTolerance = 1e-5;  // m: resting on the table, untouched
  EXPECT_NEAR(world.State(box).p_WCm.x(), 0.0, kRestTolerance);
  // The small box fell through the big one onto the table (its centre 10 mm up).
  EXPECT_NEAR(world.State(above).p_WCm.z(), 0.01, kRestTolerance);
  for (const BodyContact& c : world.Contacts()) EXPECT_FALSE(c.a == box && c.b == above);
  world.SetPairCollision(box, paddle, true);
  for (int k = 1; k <= 150; ++k) {  // back again, from x = 0.1 to -0.05
    world.SetKinematicPose(paddle, Translation(0.1 - 0.001 * k, 0, 0.011));
    world.Step();
  }
  EXPECT_LT(world.State(box).p_WCm.x(), -0.05);  // pushed ahead of the paddle
}

// A TCP frame without shapes collides with nothing: it carries a box through another one,
// which stays where it is, and the grasp holds as with a shaped holder.
TEST(DynamicsWorldTest, KinematicBodyWithoutShapesHoldsAGraspAndTouchesNothing) {
  DynamicsWorld world;
  world.AddStaticBody(Table());
  const RigidBodyId held =
      world.AddDynamicBody(BoxBody("held", {0.02, 0.02, 0.02}, Translation(-0.1, 0, 0.05)));
  const RigidBodyId standing =
      world.AddDynamicBody(BoxBody("standing", {0.04, 0.04, 0.04}, Translation(0.1, 0, 0.02)));
  const RigidBodyId tcp = world.AddKinematicBody("tcp", {}, Translation(-0.1, 0, 0.05));
  world.SetPairCollision(held, standing, false);
  world.Grasp(held, tcp);
  for (int k = 1; k <= 300; ++k) {  // 0.3 m along x in 0.3 s, through the standing box
    world.SetKinematicPose(tcp, Translation(-0.1 + 0.001 * k, 0, 0.05));
    world.Step();
  }
  // Carried at 1 m/s, the part is off the TCP by about one step of its motion (v dt).
  constexpr double kOneStepAtSpeed = 1.0 * 1e-3 * 1.5;  // m: v dt, and half again for the solver
  EXPECT_NEAR(world.State(held).p_WCm.x(), 0.2, kOneStepAtSpeed);
  world.SetPose(tcp, Translation(0.1, 0, 0.02));  // into the standing box: it collides with nothing
  StepFor(world, 0.1);
  constexpr double kRestTolerance = 1e-5;  // m: resting on the table, untouched
  EXPECT_NEAR(world.State(standing).p_WCm.x(), 0.1, kRestTolerance);
  EXPECT_NEAR(world.State(standing).p_WCm.z(), 0.02, kRestTolerance);
  for (const BodyContact& c : world.Contacts()) EXPECT_NE(c.b, tcp);
}

TEST(DynamicsWorldTest, RestingBoxFallsAsleepAndSleepingCanBeOff) {
  for (const bool allow : {true, false}) {
    DynamicsSettings settings;
    settings.allow_sleeping = allow;
    DynamicsWorld world(settings);
    world.AddStaticBody(Table());
    const RigidBodyId box =
        world.AddDynamicBody(BoxBody("box", {0.04, 0.04, 0.04}, Translation(0, 0, 0.02)));
    StepFor(world, 1.0);
    EXPECT_EQ(world.State(box).sleeping, allow);
    EXPECT_EQ(world.AllAsleep(), allow);
  }
}

// A falling box hits a stack of three while a paddle sweeps through: everything that can
// differ between runs (contacts, islands, sleeping) is exercised.
std::vector<Eigen::Isometry3d> BusyScenario(const DynamicsSettings& settings = {}) {
  DynamicsWorld world(settings);
  world.AddStaticBody(Table());
  for (const DynamicBodySpec& b : StackOfThree()) world.AddDynamicBody(b);
  world.AddDynamicBody(BoxBody("dropped", {0.02, 0.02, 0.02}, Translation(0.01, 0.005, 0.2)));
  parts::BoxShape paddle_shape;
  paddle_shape.half_extents_m = {0.005, 0.05, 0.01};
  const RigidBodyId paddle =
      world.AddKinematicBody("paddle", {paddle_shape}, Translation(-0.1, 0, 0.011));
  for (int k = 1; k <= 600; ++k) {
    world.SetKinematicPose(paddle, Translation(-0.1 + 0.1 * k * kDt, 0, 0.011));
    world.Step();
  }
  std::vector<Eigen::Isometry3d> poses;
  for (RigidBodyId id = 0; id < world.BodyCount(); ++id) poses.push_back(world.State(id).X_WP);
  return poses;
}

// A plate of ten slabs dropped 20 mm onto another lying on the table, turned a quarter turn
// so that every slab of one crosses every slab of the other: the pairs of pieces that can
// touch are listed from where the bodies are, and listed again as the upper plate falls
// (far more than the list's margin), so it lands on the lower plate and rests there, its
// centre at the lower plate's thickness plus half its own (30 mm) above the table, where it
// was dropped in x and y. Listed once only, it would fall through both.
TEST(DynamicsWorldTest, PlateOfManyPiecesDroppedOntoAnotherRestsOnIt) {
  // The linear slop (1 um) at each of the two contacts and the settling of the impact.
  constexpr double kRestHeightToleranceM = 5e-5;
  const double kSize = 0.1, kThickness = 0.02, kDrop = 0.02;
  DynamicsWorld world;
  world.AddStaticBody(Table());
  world.AddDynamicBody(
      SlabPlate("lower", {kSize, kSize, kThickness}, 10, Translation(0, 0, kThickness / 2)));
  const Eigen::Isometry3d X_WUpper =
      Translation(0.001, 0.002, 1.5 * kThickness + kDrop) *
      Eigen::Isometry3d(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()));
  const RigidBodyId upper =
      world.AddDynamicBody(SlabPlate("upper", {kSize, kSize, kThickness}, 10, X_WUpper));
  StepFor(world, 0.5);
  const RigidBodyState s = world.State(upper);
  EXPECT_NEAR(s.X_WP.translation().z(), 1.5 * kThickness, kRestHeightToleranceM);
  EXPECT_NEAR(s.X_WP.translation().x(), 0.001, kRestHeightToleranceM);
  EXPECT_NEAR(s.X_WP.translation().y(), 0.002, kRestHeightToleranceM);
}

TEST(DynamicsWorldTest, SameScenarioGivesBitIdenticalPoses) {
  const auto first = BusyScenario();
  const auto second = BusyScenario();
  ASSERT_EQ(first.size(), second.size());
  for (size_t k = 0; k < first.size(); ++k) {
    EXPECT_EQ(first[k].matrix(), second[k].matrix()) << "body " << k;
  }
}

// Worlds sharing a piece cache take the faces of pieces seen before from it (the stack's
// equal boxes already within the first world), and the second world the contacts its pairs
// of pieces make at the start, where the first world's made them: the poses are those of
// worlds that make every piece's faces and test every pair themselves.
TEST(DynamicsWorldTest, PieceCacheGivesBitIdenticalPoses) {
  const auto own = BusyScenario();
  DynamicsSettings shared;
  shared.piece_cache = std::make_shared<ConvexPieceCache>();
  std::vector<size_t> first_contacts;
  for (int run = 0; run < 2; ++run) {
    const auto cached = BusyScenario(shared);
    first_contacts.push_back(shared.piece_cache->FirstContactCount());
    ASSERT_EQ(cached.size(), own.size());
    for (size_t k = 0; k < own.size(); ++k) {
      EXPECT_EQ(cached[k].matrix(), own[k].matrix()) << "run " << run << ", body " << k;
    }
  }
  // The first world left its pairs' first contacts; the second found all of them there.
  EXPECT_GT(first_contacts[0], 0u);
  EXPECT_EQ(first_contacts[1], first_contacts[0]) << "the second world's pairs met at other poses";
}

// The compounds a piece cache hands out are shared by the worlds built from it, also by worlds
// stepping at the same time on other threads (validation's jobs): each world's poses are those
// of a world that makes its own.
TEST(DynamicsWorldTest, WorldsOnThreadsShareCompoundsBitIdentically) {
  const auto own = BusyScenario();
  DynamicsSettings shared;
  shared.piece_cache = std::make_shared<ConvexPieceCache>();
  constexpr int kThreads = 3;
  std::vector<std::vector<Eigen::Isometry3d>> poses(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] { poses[t] = BusyScenario(shared); });
  }
  for (std::thread& t : threads) t.join();
  for (int t = 0; t < kThreads; ++t) {
    ASSERT_EQ(poses[t].size(), own.size());
    for (size_t k = 0; k < own.size(); ++k) {
      EXPECT_EQ(poses[t][k].matrix(), own[k].matrix()) << "thread " << t << ", body " << k;
    }
  }
}

TEST(DynamicsWorldTest, MechanicalEnergyIsKineticPlusPotential) {
  DynamicsWorld world;
  const DynamicBodySpec spec = BoxBody("box", {0.02, 0.02, 0.02}, Translation(0, 0, 1.0));
  const RigidBodyId box = world.AddDynamicBody(spec);
  const double m = spec.mass.mass_kg;
  EXPECT_NEAR(world.MechanicalEnergy(), m * kG * 1.0, 1e-12);
  StepFor(world, 0.1);
  const RigidBodyState s = world.State(box);
  // 1/2 m v^2 + m g z from the state read back (the box does not turn in free fall).
  EXPECT_NEAR(world.MechanicalEnergy(), 0.5 * m * s.v_WCm.squaredNorm() + m * kG * s.p_WCm.z(),
              1e-12);
}

TEST(DynamicsWorldTest, DivergenceChecksWorkspaceAndEnergy) {
  DynamicsWorld world;
  world.AddDynamicBody(BoxBody("box", {0.02, 0.02, 0.02}, Translation(0, 0, 0.1)));
  DivergenceLimits limits;
  limits.workspace_W = Eigen::AlignedBox3d(Eigen::Vector3d(-1, -1, 0), Eigen::Vector3d(1, 1, 1));
  EXPECT_FALSE(world.CheckDivergence(limits));
  StepFor(world, 0.2);  // falls 0.2 m: below z = 0
  auto divergence = world.CheckDivergence(limits);
  ASSERT_TRUE(divergence);
  EXPECT_EQ(divergence->kind, DivergenceKind::kLeftWorkspace);
  EXPECT_EQ(divergence->body, 0);
  EXPECT_THAT(divergence->description, ::testing::HasSubstr("'box' left the workspace"));
  limits.workspace_W.setEmpty();
  limits.max_energy_J = world.MechanicalEnergy() - 1e-6;
  divergence = world.CheckDivergence(limits);
  ASSERT_TRUE(divergence);
  EXPECT_EQ(divergence->kind, DivergenceKind::kEnergyGrowth);
}

TEST(DynamicsWorldTest, BadInputIsRejectedWithTheBodysName) {
  DynamicsWorld world;
  DynamicBodySpec box = BoxBody("crate", {0.02, 0.02, 0.02}, Translation(0, 0, 0.1));
  DynamicBodySpec massless = box;
  massless.mass.mass_kg = 0;
  asmv::testing::ExpectError([&] { world.AddDynamicBody(massless); },
                             {"'crate'", "mass must be positive"});
  DynamicBodySpec flat = box;
  flat.mass.I_Cm_P(2, 2) = 0;
  flat.mass.I_Cm_P(0, 0) = -1;
  asmv::testing::ExpectError([&] { world.AddDynamicBody(flat); }, {"'crate'", "positive definite"});
  DynamicBodySpec shapeless = box;
  shapeless.shapes_P.clear();
  asmv::testing::ExpectError([&] { world.AddDynamicBody(shapeless); },
                             {"'crate'", "no collision shapes"});
  DynamicBodySpec sticky = box;
  sticky.friction = -0.1;
  asmv::testing::ExpectError([&] { world.AddDynamicBody(sticky); }, {"'crate'", "friction"});
  StaticBodySpec empty;
  empty.name = "floor";
  asmv::testing::ExpectError([&] { world.AddStaticBody(empty); }, {"'floor'", "no triangles"});
  DynamicsSettings zero;
  zero.time_step_s = 0;
  asmv::testing::ExpectError([&] { DynamicsWorld bad(zero); }, {"time step must be positive"});
  EXPECT_EQ(world.BodyCount(), 0);
}

}  // namespace
}  // namespace asmv::sim
