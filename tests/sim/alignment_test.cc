// Alignment search at release (sim/alignment.h) on frames placed by hand.

#include "sim/alignment.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tools/base/constants.h"

namespace asmv::sim {
namespace {

// Distances are differences of decimetre-scale doubles (a few ulp of 0.3 m).
constexpr double kLengthTolerance = 1e-15;
// acos of a dot product near 1 loses about half the digits (sqrt(eps) ~ 1.5e-8).
constexpr double kAngleTolerance = 1e-7;

Eigen::Isometry3d At(double x, double y, double z) {
  return Eigen::Isometry3d(Eigen::Translation3d(x, y, z));
}

parts::MateFrame Alignment(const std::string& name, const Eigen::Isometry3d& X_PF) {
  return parts::MateFrame{name, parts::FrameRole::kAlignment, X_PF};
}

ReferenceFrame Reference(int owner, const std::string& owner_name, const std::string& frame,
                         const Eigen::Isometry3d& X_WF) {
  return ReferenceFrame{owner, owner_name, frame, X_WF};
}

TEST(FindMateTest, SnapsOntoTheReferenceWithinTheTolerances) {
  // Released 3 mm to the side and 4 mm above the seat: 5 mm away (3-4-5), within 10 mm.
  const AlignmentResult result = FindMate({Reference(0, kWorkstationName, "seat", At(0, 0, 0))},
                                          {Alignment("bottom", At(0, 0, 0))}, At(0.003, 0, 0.004));
  ASSERT_EQ(result.mates.size(), 1u);
  const Mate& mate = result.mates[0];
  EXPECT_EQ(mate.reference_owner, 0);
  EXPECT_EQ(mate.reference_owner_name, kWorkstationName);
  EXPECT_EQ(mate.reference_frame, "seat");
  EXPECT_EQ(mate.alignment_frame, "bottom");
  EXPECT_NEAR(mate.distance_m, 0.005, kLengthTolerance);
  EXPECT_NEAR(mate.angle_rad, 0, kAngleTolerance);
  EXPECT_TRUE(result.X_WP_final.isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_FALSE(result.miss);
}

TEST(FindMateTest, TheSnappedPoseBringsTheAlignmentFrameOntoTheReference) {
  // Reference turned 90 deg about z at (0.1, 0.2, 0.3); the alignment frame 10 mm above the
  // part origin. Snapped: X_WP = X_WF * X_PF^-1, so the part origin is 10 mm below the
  // reference along its z (which is world z) and the part is turned like the reference.
  Eigen::Isometry3d X_WF = At(0.1, 0.2, 0.3);
  X_WF.rotate(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()));
  const AlignmentResult result = FindMate({Reference(1, "block", "hole", X_WF)},
                                          {Alignment("tip", At(0, 0, 0.01))}, At(0.1, 0.2, 0.295));
  ASSERT_EQ(result.mates.size(), 1u);
  EXPECT_TRUE(result.X_WP_final.translation().isApprox(Eigen::Vector3d(0.1, 0.2, 0.29)));
  EXPECT_TRUE(result.X_WP_final.linear().isApprox(X_WF.linear()));
  // At release the tip was at z = 0.305: 5 mm from the reference, the z axes parallel.
  EXPECT_NEAR(result.mates[0].distance_m, 0.005, kLengthTolerance);
  EXPECT_NEAR(result.mates[0].angle_rad, 0, kAngleTolerance);
  EXPECT_EQ(result.mates[0].reference_owner, 1);
}

TEST(FindMateTest, TheNearestReferenceWins) {
  AlignmentTolerances tolerances;
  tolerances.distance_m = 0.05;
  // Released at x = 12 mm: 12 mm from the first post, 8 mm from the second.
  const AlignmentResult result = FindMate(
      {Reference(1, "base", "post_a", At(0, 0, 0)), Reference(1, "base", "post_b", At(0.02, 0, 0))},
      {Alignment("bottom", At(0, 0, 0))}, At(0.012, 0, 0), tolerances);
  ASSERT_EQ(result.mates.size(), 1u);
  EXPECT_EQ(result.mates[0].reference_frame, "post_b");
  EXPECT_NEAR(result.mates[0].distance_m, 0.008, kLengthTolerance);
  EXPECT_TRUE(result.X_WP_final.isApprox(At(0.02, 0, 0)));
}

TEST(FindMateTest, AFrameTurnedTooFarIsAMissThatNamesIt) {
  // The reference's z axis is tilted 20 deg about x: beyond the 10 deg tolerance, though
  // the origins coincide.
  Eigen::Isometry3d X_WF = Eigen::Isometry3d::Identity();
  X_WF.rotate(Eigen::AngleAxisd(20 * kRadPerDeg, Eigen::Vector3d::UnitX()));
  const Eigen::Isometry3d X_WP_release = At(0, 0, 0);
  const AlignmentResult result = FindMate({Reference(2, "plate", "slot", X_WF)},
                                          {Alignment("key", At(0, 0, 0))}, X_WP_release);
  EXPECT_TRUE(result.mates.empty());
  EXPECT_TRUE(result.X_WP_final.isApprox(X_WP_release));
  ASSERT_TRUE(result.miss);
  EXPECT_EQ(result.miss->reference_owner_name, "plate");
  EXPECT_EQ(result.miss->reference_frame, "slot");
  EXPECT_EQ(result.miss->alignment_frame, "key");
  EXPECT_NEAR(result.miss->distance_m, 0, kLengthTolerance);
  EXPECT_NEAR(result.miss->angle_rad, 20 * kRadPerDeg, kAngleTolerance);
}

TEST(FindMateTest, NoPairIsAnEmptyMiss) {
  // Only a reference frame on the part (no alignment frame): nothing to pair.
  const AlignmentResult no_alignment =
      FindMate({Reference(0, kWorkstationName, "seat", At(0, 0, 0))},
               {parts::MateFrame{"top", parts::FrameRole::kReference, At(0, 0, 0)}}, At(0, 0, 0));
  EXPECT_TRUE(no_alignment.mates.empty());
  ASSERT_TRUE(no_alignment.miss);
  EXPECT_TRUE(no_alignment.miss->reference_frame.empty());
  const AlignmentResult no_reference =
      FindMate({}, {Alignment("bottom", At(0, 0, 0))}, At(0, 0, 0));
  ASSERT_TRUE(no_reference.miss);
  EXPECT_TRUE(no_reference.miss->alignment_frame.empty());
}

TEST(FindMateTest, ACoverOnThreePostsMatesWithAllThree) {
  // Three alignment frames under a cover at the corners of a triangle, three posts' tops at
  // the same places; released 2 mm high. All three pairs are 2 mm apart: the first in the
  // part's frame order snaps, the two others then coincide exactly and mate too.
  const std::vector<parts::MateFrame> cover = {Alignment("foot_1", At(0.05, 0, 0)),
                                               Alignment("foot_2", At(-0.05, 0, 0)),
                                               Alignment("foot_3", At(0, 0.05, 0))};
  const std::vector<ReferenceFrame> posts = {Reference(1, "post_1", "top", At(0.05, 0, 0.1)),
                                             Reference(2, "post_2", "top", At(-0.05, 0, 0.1)),
                                             Reference(3, "post_3", "top", At(0, 0.05, 0.1))};
  const AlignmentResult result = FindMate(posts, cover, At(0, 0, 0.102));
  ASSERT_EQ(result.mates.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(result.mates[k].alignment_frame, "foot_" + std::to_string(k + 1));
    EXPECT_EQ(result.mates[k].reference_owner, k + 1);
    EXPECT_NEAR(result.mates[k].distance_m, 0.002, kLengthTolerance) << "measured at release";
  }
  EXPECT_TRUE(result.X_WP_final.isApprox(At(0, 0, 0.1)));
}

TEST(FindMateTest, AReferenceFrameIsMatedOnce) {
  // Two alignment frames at the same place over one reference frame: one mate only.
  const AlignmentResult result =
      FindMate({Reference(1, "block", "hole", At(0, 0, 0))},
               {Alignment("a", At(0, 0, 0)), Alignment("b", At(0, 0, 0))}, At(0, 0, 0.001));
  ASSERT_EQ(result.mates.size(), 1u);
  EXPECT_EQ(result.mates[0].alignment_frame, "a");
}

TEST(FindMateTest, FurtherFramesMustCoincideWithinTheFurtherTolerances) {
  // The second foot lands 1 mm from its post after the snap: within the 10 mm that lets a
  // first pair snap, beyond the 0.1 mm that makes a further mate.
  const AlignmentResult result =
      FindMate({Reference(1, "post_1", "top", At(0.05, 0, 0)),
                Reference(2, "post_2", "top", At(-0.051, 0, 0))},
               {Alignment("foot_1", At(0.05, 0, 0)), Alignment("foot_2", At(-0.05, 0, 0))},
               At(0, 0, 0.0005));
  ASSERT_EQ(result.mates.size(), 1u);
  EXPECT_EQ(result.mates[0].reference_owner_name, "post_1");
}

}  // namespace
}  // namespace asmv::sim
