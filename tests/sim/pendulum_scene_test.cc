// The pendulum (scenes/pendulum/README.md, "Validation") checked in physics: the pivot post's
// foot keeps the centre of mass of post and pendulum over its footprint, the pendulum hangs
// still on its pin, and the taught sequence and the smallest subassemblies of the pendulum
// and of the crossbar are valid, as worked out by hand. All 840 feasible sequences are
// valid by hand and in `asmv validate scenes/pendulum --all`; settling all 61 subassemblies
// takes about a minute on two cores, so this test settles the 11 it needs.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "planner/part_set.h"
#include "sim/plan_pipeline.h"
#include "sim/validation.h"
#include "tests/test_support.h"
#include "tools/base/error.h"

namespace asmv::sim {
namespace {

using Eigen::Vector3d;
using planner::Vertex;

// Graph vertices in the taught order (README, "Parts").
constexpr Vertex kBase(0), kPillarLeft(1), kPillarRight(2), kPostLeft(3), kPostRight(4), kPivot(5),
    kCrossbar(6), kPendulum(7), kCover(8);

// Exact polyhedral integrals of meshes written in float32 mm: only that rounding is left.
constexpr double kStlRounding_m = 1e-6;
constexpr double kStlRounding_kg = 1e-5;

struct Pendulum {
  std::shared_ptr<const PlanResult> plan;
  std::unique_ptr<SequenceValidator> validator;
};

// The committed scene planned and its validator (pair sweeps made), once per binary.
Pendulum& Load() {
  static Pendulum pendulum = [] {
    PlanRequest request;
    request.scene_path = ::asmv::testing::SourceDir() + "/scenes/pendulum";
    request.options.threads = 2;
    request.options.sequence_limit = 1;
    Pendulum p;
    p.plan = std::make_shared<const PlanResult>(RunPlanPipeline(request));
    const std::shared_ptr<const ReplayResult> replay(p.plan, &p.plan->replay);
    ValidationOptions options;
    options.jobs = 2;
    p.validator =
        std::make_unique<SequenceValidator>(p.plan->scene, replay, p.plan->graph, options);
    return p;
  }();
  return pendulum;
}

const ScenePart& Part(const Scene& scene, const std::string& id) {
  for (const ScenePart& part : scene.parts) {
    if (part.id == id) return part;
  }
  throw Error("no part " + id);
}

Vector3d CentreOfMass_W(const ScenePart& part) { return *part.X_WP_assembled * part.mass.p_PCm; }

planner::PartSet Set(std::initializer_list<Vertex> vertices) {
  planner::PartSet set(9);
  for (Vertex v : vertices) set.insert(v);
  return set;
}

TEST(PendulumSceneTest, PivotPostAndPendulumHaveTheirCentreOfMass37mmInsideTheFoot) {
  const Scene scene = LoadScene(::asmv::testing::SourceDir() + "/scenes/pendulum/scene.yaml");
  const ScenePart& post = Part(scene, "pivot_post");
  const ScenePart& pendulum = Part(scene, "pendulum");
  // By hand (README), in the assembly frame (y = world y - 500 mm): the steel post is a
  // column 30 x 20 x 122 (73200 mm^3 at y = 10), a foot 30 x 60 x 8 (14400 mm^3 at y = -10)
  // and a 32-gon pin of radius 5 and length 40 (3121.4 mm^3 at y = -20): 0.71216 kg at
  // y = 5.793 mm.
  EXPECT_NEAR(post.mass.mass_kg, 0.71216, kStlRounding_kg);
  const Vector3d post_com = CentreOfMass_W(post);
  EXPECT_NEAR(post_com.y() - 0.5, 5.7932e-3, kStlRounding_m);
  // The brass pendulum (outline 3432.4 mm^2 less the bore's 87.7, 12 thick: 0.34116 kg) is
  // symmetric about its mid-plane y = -21 and about x = 0; its centre of mass lies 45.95 mm
  // below the pin axis (z = 130), in the hub's mid-plane.
  EXPECT_NEAR(pendulum.mass.mass_kg, 0.34116, kStlRounding_kg);
  const Vector3d pendulum_com = CentreOfMass_W(pendulum);
  EXPECT_NEAR(pendulum_com.x(), 0.0, kStlRounding_m);
  EXPECT_NEAR(pendulum_com.y() - 0.5, -21e-3, kStlRounding_m);
  EXPECT_NEAR(0.130 - pendulum_com.z(), 45.95e-3, 1e-5);  // 45.955 by hand
  // Together: y = (0.71216 x 5.793 - 0.34116 x 21) / 1.05332 = -2.885 mm, over the foot
  // (y -40..20, x -15..15): 37.1 mm behind its front edge, 22.9 mm before its back edge.
  // Without the foot (a 30 x 20 x 130 column from y = 0 to 20) it would be at -1.57 mm,
  // outside the column's footprint.
  const double mass = post.mass.mass_kg + pendulum.mass.mass_kg;
  const Vector3d com = (post.mass.mass_kg * post_com + pendulum.mass.mass_kg * pendulum_com) / mass;
  constexpr double kHandRounding_m = 1e-5;  // the hand numbers' last digit
  EXPECT_NEAR(com.y() - 0.5, -2.885e-3, kHandRounding_m);
  EXPECT_NEAR(com.y() - 0.5 - (-40e-3), 37.115e-3, kHandRounding_m);
  EXPECT_NEAR(com.x(), 0.0, kStlRounding_m);
}

TEST(PendulumSceneTest, PendulumHangsStillOnItsPin) {
  Pendulum& p = Load();
  const PlacementCheck& check = p.validator->Check(Set({kBase, kPivot}), kPendulum);
  EXPECT_EQ(check.verdict, Verdict::kValid) << check.cause;
  const auto settled = p.validator->Settled(Set({kBase, kPivot, kPendulum}));
  ASSERT_NE(settled, nullptr);
  EXPECT_EQ(settled->verdict, StabilityVerdict::kStable) << settled->cause;
  // The pendulum is released with its bore concentric with the pin: it drops by the radial
  // clearance, 0.3 mm (the 32-gons of bore and pin are in phase, so it comes to rest on the
  // two faces either side of the top), and then hangs still: it turns by far less than the
  // 1 degree threshold and ends slower on average than the rest speeds.
  const BodyDrift& pendulum = settled->bodies.back();
  ASSERT_EQ(pendulum.name, "pendulum");
  constexpr double kSettleSink_m = 0.02e-3;  // contacts sink by the 1 um slop; the post too
  EXPECT_NEAR(pendulum.drift_m, 0.3e-3, kSettleSink_m);
  EXPECT_LT(pendulum.max_tilt_deg, 0.1);
  const StabilityOptions rest;
  EXPECT_LT(settled->max_window_speed_m_s, rest.rest_speed_m_s);
  EXPECT_LT(settled->max_window_angular_speed_rad_s, rest.rest_angular_speed_rad_s);
}

TEST(PendulumSceneTest, TaughtSequenceAndTheCrossbarOnItsPillarsAreValid) {
  Pendulum& p = Load();
  const std::vector<std::vector<Vertex>> taught = {{kBase, kPillarLeft, kPillarRight, kPostLeft,
                                                    kPostRight, kPivot, kCrossbar, kPendulum,
                                                    kCover}};
  p.validator->Prepare(taught);
  const SequenceVerdict verdict = p.validator->Judge(taught[0]);
  EXPECT_EQ(verdict.verdict, Verdict::kValid) << (verdict.check ? verdict.check->cause : "");
  for (size_t k = 1; k <= taught[0].size(); ++k) {
    planner::PartSet present(9);
    for (size_t i = 0; i < k; ++i) present.insert(taught[0][i]);
    const auto settled = p.validator->Settled(present);
    ASSERT_NE(settled, nullptr);
    EXPECT_EQ(settled->verdict, StabilityVerdict::kStable) << k << ": " << settled->cause;
  }
  // The crossbar on the two pillars alone (x = +-100, its centre of mass at x = 0).
  const PlacementCheck& bar =
      p.validator->Check(Set({kBase, kPillarLeft, kPillarRight}), kCrossbar);
  EXPECT_EQ(bar.verdict, Verdict::kValid) << bar.cause;
}

}  // namespace
}  // namespace asmv::sim
