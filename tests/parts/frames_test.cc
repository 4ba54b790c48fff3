#include "parts/frames.h"

#include <gtest/gtest.h>

namespace asmv::parts {
namespace {

TEST(FramesTest, RoleNamesRoundTrip) {
  for (FrameRole role : {FrameRole::kReference, FrameRole::kAlignment}) {
    EXPECT_EQ(ParseFrameRole(FrameRoleName(role)), role);
  }
  EXPECT_EQ(FrameRoleName(FrameRole::kReference), "reference");
  EXPECT_EQ(FrameRoleName(FrameRole::kAlignment), "alignment");
}

TEST(FramesTest, UnknownRoleIsNotParsed) {
  EXPECT_FALSE(ParseFrameRole("Reference").has_value());  // scene keys are lower case
  EXPECT_FALSE(ParseFrameRole("align").has_value());
  EXPECT_FALSE(ParseFrameRole("").has_value());
}

TEST(FramesTest, DefaultFrameIsTheIdentityReference) {
  const MateFrame frame;
  EXPECT_EQ(frame.role, FrameRole::kReference);
  EXPECT_TRUE(frame.X_PF.isApprox(Eigen::Isometry3d::Identity()));
}

}  // namespace
}  // namespace asmv::parts
