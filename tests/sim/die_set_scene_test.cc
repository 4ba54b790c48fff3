// The die-set (scenes/die-set/README.md, "Validation") checked in physics: the punch holder
// with the punch has its centre of mass on the line between the two diagonal guideposts'
// shoulders, and every one of the 10 feasible sequences is valid in the simulation, as
// worked out by hand (every subassembly stands on what it rests on; no taught path runs
// through a part that the precedence lets come first).

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "planner/first_failure.h"
#include "planner/subassembly_lattice.h"
#include "sim/plan_pipeline.h"
#include "sim/validation.h"
#include "tests/test_support.h"
#include "tools/base/error.h"

namespace asmv::sim {
namespace {

using Eigen::Vector3d;

// Exact polyhedral integrals of meshes written in float32 mm: only that rounding is left.
constexpr double kStlRounding_m = 1e-6;
constexpr double kStlRounding_kg = 1e-5;

const ScenePart& Part(const Scene& scene, const std::string& id) {
  for (const ScenePart& part : scene.parts) {
    if (part.id == id) return part;
  }
  throw Error("no part " + id);
}

Vector3d CentreOfMass_W(const ScenePart& part) { return *part.X_WP_assembled * part.mass.p_PCm; }

TEST(DieSetSceneTest, PunchHolderAndPunchHaveTheirCentreOfMass12_5mmInsideTheShoulders) {
  const Scene scene = LoadScene(::asmv::testing::SourceDir() + "/scenes/die-set/scene.yaml");
  const ScenePart& holder = Part(scene, "punch_holder");
  const ScenePart& punch = Part(scene, "punch");
  // By hand (README): the punch holder is 240 x 150 x 30 aluminium less two corner holes of
  // 16.5 and a central hole of 25.5 (48-gons, area 24 r^2 sin 7.5 deg): (36000 - 935.65)
  // mm^2 x 30 mm x 2.7 g/cm^3 = 2.8402 kg; the punch is steel, 48-gon shank 12.5 x 60 and
  // head 22.5 x 20: 0.4795 kg.
  EXPECT_NEAR(holder.mass.mass_kg, 2.84021, kStlRounding_kg);
  EXPECT_NEAR(punch.mass.mass_kg, 0.47953, kStlRounding_kg);
  // The plate and its holes are symmetric about the punch axis (the corner holes at
  // (-85, 45) and (85, -45)), and the punch is on it: the centre of mass of both is on the
  // punch axis, x = 0, y = 500 mm in the world.
  const Vector3d com =
      (holder.mass.mass_kg * CentreOfMass_W(holder) + punch.mass.mass_kg * CentreOfMass_W(punch)) /
      (holder.mass.mass_kg + punch.mass.mass_kg);
  EXPECT_NEAR(com.x(), 0.0, kStlRounding_m);
  EXPECT_NEAR(com.y(), 0.5, kStlRounding_m);
  // It rests on the two shoulders (rings of outer radius 12.5 mm about the post axes): the
  // support is the convex hull of two discs, a band 25 mm wide about the line between the
  // axes. The centre of mass is on that line, 96.2 mm from either axis: 12.5 mm inside the
  // band's edges. (With both posts at the back, y = 45, the punch holder of that design,
  // 240 x 120 at y -45..75, would have it 17.7 mm outside, 20.3 mm with the punch.)
  const Vector3d a = Part(scene, "guidepost_a").X_WP_assembled->translation();
  const Vector3d b = Part(scene, "guidepost_b").X_WP_assembled->translation();
  const Eigen::Vector2d along = (b - a).head<2>().normalized();
  const Eigen::Vector2d offset = (com - a).head<2>();
  const double off_line = std::abs(along.x() * offset.y() - along.y() * offset.x());
  constexpr double kShoulderRadius_m = 12.5e-3;
  const double margin = kShoulderRadius_m - off_line;
  EXPECT_NEAR(margin, 12.5e-3, kStlRounding_m);
  EXPECT_NEAR(offset.dot(along), 0.5 * (b - a).head<2>().norm(), kStlRounding_m);
  EXPECT_NEAR(offset.norm(), std::hypot(85e-3, 45e-3), kStlRounding_m);
}

TEST(DieSetSceneTest, AllTenFeasibleSequencesAreValid) {
  PlanRequest request;
  request.scene_path = ::asmv::testing::SourceDir() + "/scenes/die-set";
  request.options.threads = 2;
  const auto plan = std::make_shared<const PlanResult>(RunPlanPipeline(request));
  const std::shared_ptr<const ReplayResult> replay(plan, &plan->replay);
  ValidationOptions options;
  options.jobs = 2;
  SequenceValidator validator(plan->scene, replay, plan->graph, options);
  const auto lattice = planner::SubassemblyLattice::Build(plan->graph);
  ASSERT_TRUE(lattice);
  const planner::FirstFailureCounts counts =
      planner::CountByFirstFailure(*lattice, validator.Outcomes(*lattice), kFailureVerdicts);
  // README, "Validation": 10 valid, no unreachable, blocked, unstable or diverged.
  EXPECT_EQ(counts.succeeded, 10);
  for (const mpz_class& failed : counts.failed) EXPECT_EQ(failed, 0);
  // Twelve subassemblies, each settled once, every one standing.
  EXPECT_EQ(validator.settled().size(), 12u);
  for (const auto& [parts, result] : validator.settled()) {
    EXPECT_EQ(result->verdict, StabilityVerdict::kStable) << result->cause;
  }
}

}  // namespace
}  // namespace asmv::sim
